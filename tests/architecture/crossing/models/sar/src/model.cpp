// The SAR model reaching up into the simulator: refused.
#include "abt/sar/sim/world.hpp"
