// The exit status of every command, and the one line it prints for an error:
//   0  done
//   1  an internal failure, or a search that found no answer (ballistic-limit)
//   2  bad input (scenario, --set, CSV, checkpoint): "error: file:line: what is wrong"
//   3  the run diverged (a non-finite state): "error: diverged at step N, ..."
//   128 + N  stopped by signal N (the command itself returns it)
#pragma once
#include <cstdio>
#include <exception>

#include "core/error.hpp"
#include "io/checkpoint.hpp"

namespace demcrete::app {

enum ExitStatus : int { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitDiverged = 3 };

// Runs a command's body and maps what it throws to its line on stderr and its status.
template <class Body>
int with_exit_status(Body&& body) noexcept {
  try {
    return body();
  } catch (const CheckpointError& e) {
    std::fprintf(stderr, "%s\n", e.formatted().c_str());
    return kExitBadInput;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.formatted().c_str());
    return kExitBadInput;
  } catch (const DivergedError& e) {
    std::fprintf(stderr, "%s\n", e.formatted().c_str());
    return kExitDiverged;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", printable(e.what(), 1000).c_str());
    return kExitFailure;
  } catch (...) {
    std::fprintf(stderr, "error: internal: unknown failure\n");
    return kExitFailure;
  }
}

}  // namespace demcrete::app
