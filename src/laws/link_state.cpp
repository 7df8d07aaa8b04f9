#include "laws/link_state.hpp"

namespace demcrete {

const char* link_state_name(LinkState s) {
  switch (s) {
    case LinkState::Elastic: return "elastic";
    case LinkState::Hardening1: return "hardening1";
    case LinkState::Hardening2: return "hardening2";
    case LinkState::Unloading: return "unloading";
    case LinkState::Softening: return "softening";
    case LinkState::Broken: return "broken";
    case LinkState::Plastic: return "plastic";
  }
  return "?";
}

}  // namespace demcrete
