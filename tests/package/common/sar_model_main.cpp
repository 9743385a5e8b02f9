// The SAR model's consumer: links abt::sar alone (sar_model_check.hpp).
#include "sar_model_check.hpp"

int main() { return sar_model_check::run_model_check(); }
