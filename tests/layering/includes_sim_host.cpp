// Layering probe: firmware code must not see the host simulator. Compiled with the firmware
// targets' include path, this fails ("No such file or directory"), which the test expects.
#include "sim_host/scenario/scenario.hpp"

int probe() { return 0; }
