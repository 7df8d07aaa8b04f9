// The processes of one run (MPI ranks; docs/parallel.md). Built without MPI, or
// with MPI not initialised (the tests, the Python module), there is one rank and
// every call below does nothing. Only the program starts MPI (app/main.cpp),
// under a launcher, and then only `demcrete run` goes on.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace demcrete::comm {

// This process's rank and the number of ranks (0 and 1 without MPI).
int rank();
int ranks();

// Every rank holds an array of `element_bytes`-byte elements, the same length on
// all of them, and has written its own piece [begin[r], begin[r + 1]) (r its rank;
// begin has ranks() + 1 non-decreasing entries, begin[0] = 0): afterwards every
// rank holds every piece, copied bit for bit (as bytes: T holds no pointers).
void share_pieces(void* data, std::size_t element_bytes, const std::vector<std::size_t>& begin);

template <class T>
void share_pieces(std::vector<T>& v, const std::vector<std::size_t>& begin) {
  if (ranks() > 1) share_pieces(v.data(), sizeof(T), begin);
}

// The same into rank 0 alone: there `data` is the whole array, its own piece
// written; on rank r it is that rank's piece alone, [begin[r], begin[r + 1]).
void gather_pieces(void* data, std::size_t element_bytes, const std::vector<std::size_t>& begin);

template <class T>
void gather_pieces(std::vector<T>& v, const std::vector<std::size_t>& begin) {
  if (ranks() > 1) gather_pieces(v.data(), sizeof(T), begin);
}

// Point to point: sends send[send_begin[i] .. send_begin[i + 1]) to rank
// send_peer[i] and receives recv[recv_begin[i] .. recv_begin[i + 1]) from rank
// recv_peer[i], in elements of `element_bytes` bytes copied bit for bit; every
// peer lists this rank with the same count. Returns when all have arrived.
void exchange(const std::vector<int>& send_peer, const std::vector<std::size_t>& send_begin, const void* send,
              const std::vector<int>& recv_peer, const std::vector<std::size_t>& recv_begin, void* recv,
              std::size_t element_bytes);

// Starts MPI (threads funnelled through the main one) when built with it and
// started by a launcher (mpirun, srun; otherwise one rank without MPI).
// finish(status) ends the process. On several ranks an internal failure (a
// status from 1 to 127 other than 2, bad input, and 3, diverged, which every
// rank meets at the same point) aborts every rank with it: a rank that fails
// while the others wait in the step must not leave them waiting.
void start(int& argc, char**& argv);
[[noreturn]] void finish(int status);

// The largest of every rank's value (the same on all ranks afterwards).
int max_over_ranks(int value);
double max_over_ranks(double value);

// Each entry summed over the ranks (the same on all ranks afterwards).
void sum_over_ranks(std::vector<unsigned long long>& values);

// Rank 0's `text` on every rank (what the others pass is not read).
std::string text_of_rank0(const std::string& text);

// Every rank's `text` joined in rank order, on rank 0 (the others get an empty
// string): the rows each rank writes of a file that rank 0 writes.
std::string texts_on_rank0(const std::string& text);

}  // namespace demcrete::comm
