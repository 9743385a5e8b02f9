#pragma once
/// Writing a `TabularModel` as a `.pomdp` file that `parse_pomdp` reads back
/// into an equal model (numbers in the shortest form that reads back exactly).
///
/// Names are written when every name of a kind is a legal identifier (a
/// letter, then letters, digits, '_' or '-'; not a reserved word); otherwise
/// that kind is written as a count. Rewards are written as `values: reward`
/// (a file read with `values: cost` was negated on reading). T and O rows are
/// written entry by entry; R once per row when it does not depend on the next
/// state or the observation, else at each pair that can occur.

#include <ostream>
#include <string>

#include "abt/pomdp_file/tabular_model.hpp"

namespace abt::pomdp_file {

void write_pomdp(std::ostream& out, const TabularModel& model);

std::string to_pomdp_text(const TabularModel& model);

}  // namespace abt::pomdp_file
