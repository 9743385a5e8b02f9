// The consumers' program, for an installed abt (find_package_test) and for abt added as a
// subproject (add_subdirectory_test): plans a toy problem (coin_check.hpp) and, when the
// classic models component is there, Tiger (classic_check.hpp), with the
// pomdp_file component Tiger read from .pomdp and POMDPX text
// (pomdp_file_check.hpp), with the SAR component the paper's victim search
// (sar_check.hpp), and with the support component its tables and SVG canvas
// (support_check.hpp).
#include "coin_check.hpp"
#ifdef ABT_TEST_CLASSIC
#include "classic_check.hpp"
#endif
#ifdef ABT_TEST_POMDP_FILE
#include "pomdp_file_check.hpp"
#endif
#ifdef ABT_TEST_SAR
#include "sar_check.hpp"
#endif
#ifdef ABT_TEST_SUPPORT
#include "support_check.hpp"
#endif

int main() {
  int failed = coin::run_check();
#ifdef ABT_TEST_CLASSIC
  failed |= classic_check::run_tiger_check();
#endif
#ifdef ABT_TEST_POMDP_FILE
  failed |= pomdp_file_check::run_reader_check();
#endif
#ifdef ABT_TEST_SAR
  failed |= sar_check::run_search_check();
  failed |= sar_check::run_onboard_check();
  failed |= sar_check::run_report_check();
#endif
#ifdef ABT_TEST_SUPPORT
  failed |= support_check::run_support_check();
#endif
  return failed;
}
