// The processes of an island-model run: one island per MPI rank (Open MPI), exchanging migrants at
// generation barriers. Only island_network.cpp knows about MPI; built without it
// (JOINTLY_HAVE_MPI unset), `compiled_in()` is false and every process is a network of one, so
// everything else builds and runs as before.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace jointly {

// Who sends migrants to whom.
//   ring  island r sends to r + 1 and receives from r - 1 (mod N): good solutions spread one island
//         a migration, so the islands stay diverse for longer;
//   full  every island sends to every other: each receives the N - 1 others' migrants, in rank
//         order, and keeps the best of them (fastest spread, least diversity).
enum class Topology { ring, full };

std::optional<Topology> topology_named(std::string_view name);  // "ring", "full"

// The islands that island `rank` of `islands` receives from, in rank order (none when alone).
std::vector<int> migration_sources(Topology topology, int rank, int islands);
// The islands it sends to, in rank order.
std::vector<int> migration_destinations(Topology topology, int rank, int islands);

class IslandNetwork {
 public:
  static bool compiled_in();

  // Joins the MPI run (initialising MPI if nobody has); a process started without mpirun is an
  // island network of one.
  IslandNetwork();
  ~IslandNetwork();  // finalises MPI if this network initialised it
  IslandNetwork(const IslandNetwork&) = delete;
  IslandNetwork& operator=(const IslandNetwork&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  // Every island calls this at the same generation (a collective): sends `message` to each of its
  // destinations and returns what each of its sources sent, in the order of migration_sources().
  // The result depends only on what was sent, never on the order messages arrive in.
  std::vector<std::string> exchange(const std::string& message, Topology topology) const;

  // Rank 0 gets every island's message in rank order; the others get nothing. A collective.
  std::vector<std::string> gather(const std::string& message) const;

  // Whether `value` is true on every island (a collective): so that a problem found on one island
  // (a bad checkpoint) stops them all, instead of leaving the others waiting.
  bool all(bool value) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  [[maybe_unused]] bool owns_mpi_ = false;  // read only where MPI is compiled in
};

}  // namespace jointly
