// The flight layer reaching into the simulator's truth: refused.
#include "abt/sar/sim/vehicle.hpp"
