// The exit status of every command, and the one line it prints for an error:
//   0  done
//   1  an internal failure, or a search that found no answer (ballistic-limit)
//   2  bad input (scenario, --set, CSV, checkpoint): "error: file:line: what is wrong"
//   3  the run diverged (a non-finite state): "error: diverged at step N, ..."
//   128 + N  stopped by signal N (the command itself returns it)
#pragma once
#include <exception>
#include <iostream>
#include <string>

#include "core/error.hpp"
#include "io/checkpoint.hpp"

namespace demcrete::app {

enum ExitStatus : int { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitDiverged = 3 };

// Runs a command's body and maps what it throws to its line on stderr (std::cerr,
// which the fuzz harnesses capture) and its status.
template <class Body>
int with_exit_status(Body&& body) noexcept {
  const auto line = [](const std::string& text) { std::cerr << text << '\n' << std::flush; };
  try {
    return body();
  } catch (const CheckpointError& e) {
    line(e.formatted());
    return kExitBadInput;
  } catch (const InputError& e) {
    line(e.formatted());
    return kExitBadInput;
  } catch (const DivergedError& e) {
    line(e.formatted());
    return kExitDiverged;
  } catch (const std::exception& e) {
    line("error: internal: " + printable(e.what(), 1000));
    return kExitFailure;
  } catch (...) {
    line("error: internal: unknown failure");
    return kExitFailure;
  }
}

}  // namespace demcrete::app
