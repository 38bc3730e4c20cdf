# Fails when the nanopb header would give firmware a callback (an unbounded field).
file(READ ${HEADER} text)
string(FIND "${text}" "pb_callback_t" pos)
if(NOT pos EQUAL -1)
  message(FATAL_ERROR "${HEADER}: a field has no bound in link.options and became pb_callback_t")
endif()
