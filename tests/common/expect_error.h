// Checking that bad input is refused with a message that names what is wrong.
#pragma once
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"

namespace apprentice::test {

/// Expects f() to throw apprentice::Error with `fragment` (an option, a file, a value) in its
/// message.
template <class F>
void expectErrorNaming(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no error naming " << fragment;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace apprentice::test
