#pragma once
#include "abt/detail/format.hpp"
