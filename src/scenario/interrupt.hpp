// SIGINT and SIGTERM during a run (docs/reliability.md): the handler only sets a
// flag (async-signal-safe); the time loop reads it after each step, writes a
// checkpoint and stops. A second signal of either kind ends the process at once.
#pragma once

namespace demcrete {

// Installs the handlers for SIGINT and SIGTERM (idempotent).
void install_interrupt_handlers();

// 0, or the first signal received since install_interrupt_handlers().
int interrupt_signal();

// Records `signal` as received when none was: on several MPI ranks, the signal
// another rank received (the run loop agrees on it after each step).
void note_interrupt(int signal);

// "SIGINT", "SIGTERM".
const char* signal_name(int signal);

}  // namespace demcrete
