# placeholder until the firmware core lands in this session
