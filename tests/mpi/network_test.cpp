// The MPI layer on its own: who receives what, whatever the order messages arrive in.
#include "island_test_support.hpp"

#include <gtest/gtest.h>

#include <string>

namespace jointly::test {
namespace {

// Of a different length on each rank, so that a receive of the wrong size would show.
std::string greeting(int rank) {
  std::string message = "island ";
  message += std::to_string(rank);
  message.append(static_cast<std::size_t>(rank) * 1000, '.');
  return message;
}

TEST(IslandNetwork, RunsOnTwoRanks) {
  // The ctest entry starts two; a single process would make every other test here vacuous.
  EXPECT_EQ(network().size(), 2);
  EXPECT_TRUE(IslandNetwork::compiled_in());
}

TEST(IslandNetwork, RingDeliversThePreviousIslandsMessage) {
  const IslandNetwork& net = network();
  const std::vector<std::string> got = net.exchange(greeting(net.rank()), Topology::ring);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], greeting((net.rank() + net.size() - 1) % net.size()));
}

TEST(IslandNetwork, SuccessiveExchangesStayInOrder) {
  const IslandNetwork& net = network();
  for (int generation = 0; generation < 5; ++generation) {
    const std::string mine = greeting(net.rank()) + " generation " + std::to_string(generation);
    const std::vector<std::string> got = net.exchange(mine, Topology::full);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(net.size() - 1));
    int k = 0;
    for (int source = 0; source < net.size(); ++source)
      if (source != net.rank()) {
        EXPECT_EQ(got[k++], greeting(source) + " generation " + std::to_string(generation));
      }
  }
}

TEST(IslandNetwork, GatherGivesRankZeroEveryMessageInRankOrder) {
  const IslandNetwork& net = network();
  const std::vector<std::string> got = net.gather(greeting(net.rank()));
  if (net.rank() != 0) {
    EXPECT_TRUE(got.empty());
    return;
  }
  ASSERT_EQ(got.size(), static_cast<std::size_t>(net.size()));
  for (int r = 0; r < net.size(); ++r) EXPECT_EQ(got[r], greeting(r));
}

TEST(IslandNetwork, AllIsFalseWhenOneIslandSaysNo) {
  const IslandNetwork& net = network();
  EXPECT_TRUE(net.all(true));
  EXPECT_FALSE(net.all(net.rank() != 1));
}

}  // namespace
}  // namespace jointly::test
