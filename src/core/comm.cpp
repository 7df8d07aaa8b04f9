#include "core/comm.hpp"

#include <algorithm>
#include <cstdlib>

#ifdef DEMCRETE_WITH_MPI
#include <mpi.h>

#include <climits>
#include <stdexcept>
#include <string>
#endif

namespace demcrete::comm {

#ifdef DEMCRETE_WITH_MPI

namespace {
bool started() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  return initialised && !finalised;
}
}  // namespace

int rank() {
  if (!started()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int ranks() {
  if (!started()) return 1;
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

namespace {

// One piece per rank, [begin[r], begin[r + 1]), counted in elements of a
// contiguous type of element_bytes bytes (2^31 elements at most); the type is
// freed with the layout.
struct Pieces {
  MPI_Datatype element;
  std::vector<int> counts, displacements;
  Pieces(std::size_t element_bytes, const std::vector<std::size_t>& begin, const char* what, int n)
      : counts(n), displacements(n) {
    if (begin.size() != static_cast<std::size_t>(n) + 1)
      throw std::logic_error(std::string(what) + ": one piece per rank");
    if (begin.back() > static_cast<std::size_t>(INT_MAX))
      throw std::length_error(std::string(what) + ": over 2^31 elements");
    MPI_Type_contiguous(static_cast<int>(element_bytes), MPI_BYTE, &element);
    MPI_Type_commit(&element);
    for (int r = 0; r < n; ++r) {
      displacements[r] = static_cast<int>(begin[r]);
      counts[r] = static_cast<int>(begin[r + 1] - begin[r]);
    }
  }
  ~Pieces() { MPI_Type_free(&element); }
  Pieces(const Pieces&) = delete;
  Pieces& operator=(const Pieces&) = delete;
};

}  // namespace

void share_pieces(void* data, std::size_t element_bytes, const std::vector<std::size_t>& begin) {
  const int n = ranks();
  if (n <= 1 || element_bytes == 0) return;
  Pieces p(element_bytes, begin, "share_pieces", n);
  MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, data, p.counts.data(), p.displacements.data(), p.element,
                 MPI_COMM_WORLD);
}

void gather_pieces(void* data, std::size_t element_bytes, const std::vector<std::size_t>& begin) {
  const int n = ranks();
  if (n <= 1 || element_bytes == 0) return;
  Pieces p(element_bytes, begin, "gather_pieces", n);
  const int r = rank();
  if (r == 0)
    MPI_Gatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, data, p.counts.data(), p.displacements.data(), p.element, 0,
                MPI_COMM_WORLD);
  else
    MPI_Gatherv(data, p.counts[r], p.element, nullptr, nullptr, nullptr, p.element, 0, MPI_COMM_WORLD);
}

void exchange(const std::vector<int>& send_peer, const std::vector<std::size_t>& send_begin, const void* send,
              const std::vector<int>& recv_peer, const std::vector<std::size_t>& recv_begin, void* recv,
              std::size_t element_bytes) {
  if (ranks() <= 1) return;
  std::vector<MPI_Request> requests;
  requests.reserve(send_peer.size() + recv_peer.size());
  const auto bytes = [&](const std::vector<std::size_t>& begin, std::size_t i) {
    const std::size_t n = (begin[i + 1] - begin[i]) * element_bytes;
    if (n > static_cast<std::size_t>(INT_MAX)) throw std::length_error("exchange: over 2^31 bytes a message");
    return static_cast<int>(n);
  };
  // The receives first, so that no message waits for its buffer.
  for (std::size_t i = 0; i < recv_peer.size(); ++i) {
    requests.emplace_back();
    MPI_Irecv(static_cast<char*>(recv) + recv_begin[i] * element_bytes, bytes(recv_begin, i), MPI_BYTE, recv_peer[i],
              0, MPI_COMM_WORLD, &requests.back());
  }
  for (std::size_t i = 0; i < send_peer.size(); ++i) {
    requests.emplace_back();
    MPI_Isend(static_cast<const char*>(send) + send_begin[i] * element_bytes, bytes(send_begin, i), MPI_BYTE,
              send_peer[i], 0, MPI_COMM_WORLD, &requests.back());
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
}

void start(int& argc, char**& argv) {
  if (started()) return;
  // Only when a launcher (mpirun, srun) started several ranks: a plain `demcrete
  // run`, or one rank, or a sweep's point started by a rank, runs without MPI's
  // start-up (a singleton start costs time and may print).
  const auto above_one = [](const char* name) {
    const char* value = std::getenv(name);
    return value && std::atol(value) > 1;
  };
  if (!above_one("OMPI_COMM_WORLD_SIZE") && !above_one("PMI_SIZE") &&
      !(std::getenv("PMIX_RANK") && above_one("SLURM_STEP_NUM_TASKS")))
    return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
}

void finish(int status) {
  if (started()) {
    // Bad input (2) and a diverged run (3) end every rank at the same point, as
    // does a signal (128 + N, after the same step): those finish normally.
    if (ranks() > 1 && status != 0 && status != 2 && status != 3 && status < 128) MPI_Abort(MPI_COMM_WORLD, status);
    MPI_Finalize();
  }
  std::exit(status);
}

int max_over_ranks(int value) {
  if (ranks() <= 1) return value;
  int result = value;
  MPI_Allreduce(&value, &result, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return result;
}

double max_over_ranks(double value) {
  if (ranks() <= 1) return value;
  double result = value;
  MPI_Allreduce(&value, &result, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return result;
}

void sum_over_ranks(std::vector<unsigned long long>& values) {
  if (ranks() <= 1 || values.empty()) return;
  MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_UNSIGNED_LONG_LONG, MPI_SUM,
                MPI_COMM_WORLD);
}

#else

void start(int&, char**&) {}
void finish(int status) { std::exit(status); }
int rank() { return 0; }
int ranks() { return 1; }
void share_pieces(void*, std::size_t, const std::vector<std::size_t>&) {}
void gather_pieces(void*, std::size_t, const std::vector<std::size_t>&) {}
void exchange(const std::vector<int>&, const std::vector<std::size_t>&, const void*, const std::vector<int>&,
              const std::vector<std::size_t>&, void*, std::size_t) {}
int max_over_ranks(int value) { return value; }
double max_over_ranks(double value) { return value; }
void sum_over_ranks(std::vector<unsigned long long>&) {}

#endif

std::string text_of_rank0(const std::string& text) {
  if (ranks() <= 1) return text;
  const auto length = static_cast<std::size_t>(max_over_ranks(rank() == 0 ? static_cast<int>(text.size()) : 0));
  std::vector<char> bytes(length);
  if (rank() == 0) bytes.assign(text.begin(), text.end());
  std::vector<std::size_t> begin(static_cast<std::size_t>(ranks()) + 1, length);
  begin[0] = 0;
  share_pieces(bytes, begin);
  return std::string(bytes.begin(), bytes.end());
}

std::string texts_on_rank0(const std::string& text) {
  if (ranks() <= 1) return text;
  const auto n = static_cast<std::size_t>(ranks()), r = static_cast<std::size_t>(rank());
  std::vector<unsigned long long> lengths(n, 0);
  lengths[r] = text.size();
  sum_over_ranks(lengths);
  std::vector<std::size_t> begin(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) begin[i + 1] = begin[i] + lengths[i];
  std::vector<char> bytes(r == 0 ? begin[n] : text.size());
  std::copy(text.begin(), text.end(), bytes.begin());
  gather_pieces(bytes, begin);
  return r == 0 ? std::string(bytes.begin(), bytes.end()) : std::string();
}

}  // namespace demcrete::comm
