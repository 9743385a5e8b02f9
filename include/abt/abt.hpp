#pragma once
/// The whole public interface of the core: the model concept, the solver, its
/// budgets and the simulation loop.

#include "abt/budget.hpp"
#include "abt/change.hpp"
#include "abt/errors.hpp"
#include "abt/model.hpp"
#include "abt/random.hpp"
#include "abt/simulate.hpp"
#include "abt/solver.hpp"
