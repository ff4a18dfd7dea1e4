#pragma once

#include <jointly/evolve/island_network.hpp>

namespace jointly::test {

// The network of this test process (MPI is initialised on first use and finalised at exit).
const IslandNetwork& network();

}  // namespace jointly::test
