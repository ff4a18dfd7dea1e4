#include <jointly/evolve/island_network.hpp>

#ifdef JOINTLY_HAVE_MPI
#include <mpi.h>
#endif

#include <climits>

namespace jointly {

std::optional<Topology> topology_named(std::string_view name) {
  if (name == "ring") return Topology::ring;
  if (name == "full") return Topology::full;
  return std::nullopt;
}

std::vector<int> migration_sources(Topology topology, int rank, int islands) {
  if (islands < 2) return {};
  if (topology == Topology::ring) return {(rank + islands - 1) % islands};
  std::vector<int> others;
  for (int r = 0; r < islands; ++r)
    if (r != rank) others.push_back(r);
  return others;
}

std::vector<int> migration_destinations(Topology topology, int rank, int islands) {
  if (islands < 2) return {};
  if (topology == Topology::ring) return {(rank + 1) % islands};
  return migration_sources(topology, rank, islands);  // everyone but itself, both ways
}

#ifdef JOINTLY_HAVE_MPI

namespace {

constexpr int kMigrationTag = 1;

int message_size(const std::string& message) {
  if (message.size() > static_cast<std::size_t>(INT_MAX)) throw std::length_error("island message over 2 GiB");
  return static_cast<int>(message.size());
}

// A message of unknown length from `source`: probed for its size first.
std::string receive(int source) {
  MPI_Status status;
  MPI_Probe(source, kMigrationTag, MPI_COMM_WORLD, &status);
  int size = 0;
  MPI_Get_count(&status, MPI_CHAR, &size);
  std::string message(static_cast<std::size_t>(size), '\0');
  MPI_Recv(message.data(), size, MPI_CHAR, source, kMigrationTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return message;
}

}  // namespace

bool IslandNetwork::compiled_in() { return true; }

IslandNetwork::IslandNetwork() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    MPI_Init(nullptr, nullptr);
    owns_mpi_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

IslandNetwork::~IslandNetwork() {
  if (owns_mpi_) MPI_Finalize();
}

std::vector<std::string> IslandNetwork::exchange(const std::string& message, Topology topology) const {
  const std::vector<int> destinations = migration_destinations(topology, rank_, size_);
  std::vector<MPI_Request> sends(destinations.size());
  for (std::size_t k = 0; k < destinations.size(); ++k)  // MPI does not write through the buffer
    MPI_Isend(const_cast<char*>(message.data()), message_size(message), MPI_CHAR, destinations[k], kMigrationTag,
              MPI_COMM_WORLD, &sends[k]);
  // Received by source, in rank order: messages from one source arrive in the order they were sent
  // (MPI's non-overtaking rule), so each call reads exactly this generation's message.
  std::vector<std::string> received;
  for (int source : migration_sources(topology, rank_, size_)) received.push_back(receive(source));
  MPI_Waitall(static_cast<int>(sends.size()), sends.data(), MPI_STATUSES_IGNORE);
  return received;
}

std::vector<std::string> IslandNetwork::gather(const std::string& message) const {
  int size = message_size(message);
  std::vector<int> sizes(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
  MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(sizes.size());
  long long total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    if (total > INT_MAX) throw std::length_error("island messages over 2 GiB");
    offsets[r] = static_cast<int>(total);
    total += sizes[r];
  }
  std::string all(static_cast<std::size_t>(total), '\0');
  MPI_Gatherv(message.data(), size, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> messages;
  for (std::size_t r = 0; r < sizes.size(); ++r)
    messages.push_back(all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
  return messages;
}

bool IslandNetwork::all(bool value) const {
  int mine = value ? 1 : 0, every = 0;
  MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  return every != 0;
}

#else

bool IslandNetwork::compiled_in() { return false; }

// Without MPI every process is an island network of one: it has nobody to exchange with.
IslandNetwork::IslandNetwork() = default;
IslandNetwork::~IslandNetwork() = default;

std::vector<std::string> IslandNetwork::exchange(const std::string&, Topology) const { return {}; }
std::vector<std::string> IslandNetwork::gather(const std::string& message) const { return {message}; }
bool IslandNetwork::all(bool value) const { return value; }

#endif

}  // namespace jointly
