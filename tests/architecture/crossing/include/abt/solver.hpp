#pragma once
// A core header that reaches for Eigen: the layer check must refuse it.
#include <Eigen/Core>
#include <vector>
