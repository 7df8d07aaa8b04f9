// State carried by every interaction between two DEs (SPEC 3): the kind of
// interaction, the link state used by every statistic, and the history of the
// normal law. Kept small and trivially copyable: it is streamed every step and
// written verbatim to checkpoints.
#pragma once
#include <cstdint>

namespace demcrete {

// What law an interaction follows.
enum class InteractionKind : std::uint8_t {
  Contact = 0,       // compression-only frictional contact (SPEC 3.4); also broken links
  ConcreteLink = 1,  // cohesive concrete-concrete or concrete-steel link (SPEC 3.1-3.3)
  SteelLink = 2,     // consecutive DEs of one rebar bar (SPEC 3.6)
};

// Link states of SPEC 3.1 ("elastic" covers AB and AE).
enum class LinkState : std::uint8_t {
  Elastic = 0,
  Hardening1 = 1,
  Hardening2 = 2,
  Unloading = 3,
  Softening = 4,
  Broken = 5,
  Plastic = 6,  // steel link past F_y (SPEC 3.6)
};

const char* link_state_name(LinkState s);

// Bits of LinkHistory::flags.
enum LinkFlag : std::uint8_t {
  kEverHardened = 1u << 0,  // the link has been on BC or CD at least once
  kEverSoftened = 1u << 1,  // the link has been past w_t at least once
  kWasCohesive = 1u << 2,   // created as a cohesive concrete link at t = 0
  kWasSteel = 1u << 3,      // created as a rebar link at t = 0
  // A cache of the force loop, not part of the model: both DEs were frozen
  // (fully fixed, at rest) and the interaction's last step gave exact zeros
  // (forces, shear, moment, energies), so while they stay frozen it is skipped
  // (docs/performance.md). Cleared when one of them stops being frozen, and at
  // the rebuild after a DE was moved from outside the step (Simulation::move_particle).
  kFrozenAtRest = 1u << 4,
  kBrokeInShear = 1u << 5,  // the link lost its cohesion by sliding (SPEC 3.2), not in tension
};

// History of the normal law of one interaction, and its kind. For a frictional
// contact: d_init is its reference distance (0 for a pair never linked: R_i +
// R_j; a broken link: the distance at which it carried no force), max_closure
// its own delta_max when contacts harden, state its branch; a broken link keeps
// its flags. Packed to 4-byte alignment: 28 bytes instead of 32 (the store holds
// one per interaction; docs/performance.md). x86-64 loads a double at any
// address, and every access goes through the struct, so the compiler knows.
#pragma pack(push, 4)
struct LinkHistory {
  double d_init = 0.0;        // m, centre distance at creation (SPEC 3)
  double max_closure = 0.0;   // m, concrete: delta_max, the largest closure reached past delta_1 (0: never)
                              //    steel: plastic elongation u_p (signed, m)
  double max_opening = 0.0;   // m, concrete: largest opening w reached past w_t (0: never)
  LinkState state = LinkState::Elastic;
  std::uint8_t flags = 0;
  InteractionKind kind = InteractionKind::Contact;  // what law the interaction follows
};
#pragma pack(pop)
static_assert(sizeof(LinkHistory) == 28, "LinkHistory is 3 doubles and 3 bytes, 4-byte aligned");

// A cohesive link (concrete or rebar) that has broken: it is a contact now.
// Its `state` is then the contact's normal-law state; statistics and outputs
// call it broken.
inline bool is_broken_link(const LinkHistory& h) {
  return h.kind == InteractionKind::Contact && (h.flags & (kWasCohesive | kWasSteel));
}

// The state the statistics and outputs report: Broken for a broken link.
inline LinkState reported_state(const LinkHistory& h) { return is_broken_link(h) ? LinkState::Broken : h.state; }

}  // namespace demcrete
