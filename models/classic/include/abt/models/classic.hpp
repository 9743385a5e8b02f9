#pragma once
/// The classic benchmark problems, as TAPIR and DESPOT run them: Tiger, Tag
/// and RockSample (see `docs/BENCHMARKS.md` for their definitions).

#include "abt/models/rocksample.hpp"
#include "abt/models/tag.hpp"
#include "abt/models/tiger.hpp"
