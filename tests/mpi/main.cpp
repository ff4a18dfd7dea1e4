// The island tests run under `mpirun -n 2`: every rank runs every test, and a test passes only if
// it passes on both (mpirun fails when any rank does). One network for the whole program, since MPI
// is initialised once per process; only rank 0 prints gtest's report.
#include "island_test_support.hpp"

#include <gtest/gtest.h>

namespace jointly::test {

const IslandNetwork& network() {
  static IslandNetwork instance;
  return instance;
}

}  // namespace jointly::test

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const jointly::IslandNetwork& net = jointly::test::network();
  if (net.rank() != 0) delete testing::UnitTest::GetInstance()->listeners().Release(
      testing::UnitTest::GetInstance()->listeners().default_result_printer());
  const int failed = RUN_ALL_TESTS();
  // Every rank's verdict decides, so that a failure on rank 1 is not hidden by rank 0's report.
  return net.all(failed == 0) ? 0 : 1;
}
