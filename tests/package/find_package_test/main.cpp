// Plans with an installed abt: on a toy problem (common/coin_check.hpp) and,
// when the classic models component is there, on Tiger (common/classic_check.hpp).
#include "coin_check.hpp"
#ifdef ABT_TEST_CLASSIC
#include "classic_check.hpp"
#endif

int main() {
  int failed = coin::run_check();
#ifdef ABT_TEST_CLASSIC
  failed |= classic_check::run_tiger_check();
#endif
  return failed;
}
