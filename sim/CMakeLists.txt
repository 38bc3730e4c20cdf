# placeholder until the simulator lands in this session
