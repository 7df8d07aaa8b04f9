// The vectorised part of the force loop (docs/performance.md): for a batch of
// kLinkBatch consecutive interactions of the store (of one or more `first` DEs),
// the kinematics of every interaction, and the whole step of every concrete link
// that is virgin (never past delta1 or w_t) and stays on AB/AE within its
// Mohr-Coulomb limit: by far the most common case. Written as straight-line
// arithmetic over structure-of-arrays lanes, with the law's branches as
// selects, so that the compiler turns it into SIMD code; compiled for the
// baseline, AVX2 and AVX-512 processors, chosen at run time. The arithmetic is
// that of concrete_link_constants, concrete_normal_force and
// concrete_shear_moment (laws/concrete_law.hpp) on that branch, in the same
// order, and floating-point contraction is off (CMakeLists.txt): every variant
// computes the same bits as the scalar functions.
//
// The kernel also takes the frictional contacts, with the zero-force distance
// the caller gives (R_i + R_j, or less for a broken link: D_init, or D_init
// - delta_p if it had been compacted): frictional_contact
// (laws/contact_law.hpp) when they touch, and the force loop's separated case
// when they do not, with the same arithmetic.
//
// And, in a second loop run only when the batch holds some, the rebar links
// that have never yielded and stay elastic, unbroken, with their shear and
// moment inside the limits: steel_link_constants, steel_normal_force,
// steel_shear_moment and steel_stored_energy (laws/steel_law.hpp) on that
// branch, in the same order.
//
// And, in a loop run only when the batch holds some, the concrete links that have
// cracked in tension but never been past delta1 (in the impacts, most of the
// links with a history), while they stay unbroken and off BC, inside their
// Mohr-Coulomb limit: concrete_normal_force on the softening line, its secant or
// AB, and concrete_stored_energy, as interaction_step calls them.
//
// What leaves these branches (a link past delta1 or w_t, a link that slides, a
// link hardened before, a rebar link that yields) is marked
// `fast = kGeneralLane`, and the caller's general path takes it from the
// kinematics.
#pragma once
#include <cstdint>

#include "core/vec.hpp"
#include "laws/concrete_law.hpp"
#include "laws/steel_params.hpp"

namespace demcrete {

inline constexpr int kLinkBatch = 16;

// LinkBatch::lane, what the caller knows of an interaction before the step:
inline constexpr std::int32_t kGeneralLane = 0;    // the general law
inline constexpr std::int32_t kVirginLink = 1;     // a concrete link, Elastic, never past delta1 or w_t
inline constexpr std::int32_t kSimpleContact = 2;  // a contact, with `touch` and `contact_young` given
inline constexpr std::int32_t kElasticRebar = 4;   // a rebar link, Elastic (never yielded), LinkBatch::has_rebar set
inline constexpr std::int32_t kCrackedLink = 5;    // a concrete link, Softening, w_max > 0, never past delta1,
                                                   // with max_opening_before given and LinkBatch::has_cracked set
// LinkBatch::fast, what the kernel did: kGeneralLane (nothing), kVirginLink
// (the link stayed on AB/AE inside its limit), kSimpleContact (a contact that
// touches), kElasticRebar (the rebar link stayed elastic, unbroken, its shear
// and moment inside their limits), kCrackedLink (the cracked link stayed
// unbroken, off BC, inside its limit; its new w_max in max_opening_after), or
inline constexpr std::int32_t kSeparatedContact = 3;  // a contact apart: no force, its shear released

// The kernel reads and writes arrays of Vec3 as xyz triples of doubles.
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
inline double* as_doubles(Vec3* v) { return reinterpret_cast<double*>(v); }
inline const double* as_doubles(const Vec3* v) { return reinterpret_cast<const double*>(v); }

// What one step needs beyond the batch: the DE arrays and the law.
struct LinkKernelContext {
  const double* position;          // xyz per DE, m
  const double* velocity;          // xyz per DE, m/s (t - dt/2)
  const double* angular_velocity;  // xyz per DE, rad/s (t - dt/2)
  const double* radius;            // m
  double step;                     // s, 0 at the first evaluation
  ConcreteMaterial concrete;
  double inverse_ks_over_kn;       // 0 when ks/kn = 0
  double inverse_beta;             // 1/beta_r, 0 when beta_r = 0
  SteelParams steel;               // the rebar law (kElasticRebar lanes)
};

// Structure of arrays over the lanes of a batch. Lanes past `count` (the last
// batch of a block) are filled by the caller with a copy of a real lane and
// their results ignored: the kernel always runs all kLinkBatch lanes, which
// keeps it free of a scalar remainder loop.
struct LinkBatch {
  // Filled by the caller: the interaction and its state before the step.
  int count = 0;
  bool has_rebar = false;           // some lane is kElasticRebar: the kernel runs the rebar law too
  bool has_contact = false;         // some lane is kSimpleContact: the kernel runs the contact law too
  bool has_cracked = false;         // some lane is kCrackedLink: the kernel runs the cracked links too
  Index index[kLinkBatch];          // the interactions (store indices, increasing)
  Index first[kLinkBatch];          // DE i
  Index second[kLinkBatch];         // DE j
  double d_init[kLinkBatch];        // m (unused for a contact)
  std::int32_t lane[kLinkBatch];     // kGeneralLane, kVirginLink, kSimpleContact, kElasticRebar or kCrackedLink
  double touch[kLinkBatch];          // m, kSimpleContact: the contact's zero-force distance
  double contact_young[kLinkBatch];  // Pa, kSimpleContact: E of its K_n = E R_avg
  double shear_before[3][kLinkBatch];   // N, stored shear force
  double moment_before[3][kLinkBatch];  // N m, stored moment
  double normal_force_before[kLinkBatch];  // N, at the last step
  double max_opening_before[kLinkBatch];   // m, kCrackedLink: w_max, the largest opening past w_t
  // Kinematics, every lane.
  double normal[3][kLinkBatch];     // n from i to j
  double shear[3][kLinkBatch];      // the stored shear turned with the frame, in the tangent plane
  double moment[3][kLinkBatch];     // the stored moment turned with the frame
  double tangential_increment[3][kLinkBatch];  // m, du_s of j relative to i at the contact point
  double rotation_increment[3][kLinkBatch];    // rad, (w_j - w_i) dt
  double distance[kLinkBatch], distance_prev[kLinkBatch];  // m
  double lever_i[kLinkBatch], lever_j[kLinkBatch];         // m, contact point from i and from j
  double radius_i[kLinkBatch], radius_j[kLinkBatch];       // m
  // Results of the lanes with fast != kGeneralLane (the others: unspecified).
  std::int32_t fast[kLinkBatch];
  double shear_after[3][kLinkBatch];      // N, the new stored shear
  double moment_after[3][kLinkBatch];     // N m, the new stored moment
  double normal_force_after[kLinkBatch];  // N
  double max_opening_after[kLinkBatch];   // m, kCrackedLink: w_max after the step
  double force_on_second[3][kLinkBatch];  // N, -F n + F_s (the first DE gets minus this)
  double torque_on_first[3][kLinkBatch];  // N m, -(a_i n x F_s + M)
  double torque_on_second[3][kLinkBatch];  // N m, M - a_j n x F_s
  double plastic[kLinkBatch];   // J, link: dissipated this step (normal round-off + moment slip; rebar: round-off)
  double friction[kLinkBatch];  // J, contact: dissipated by sliding (or released: apart) this step
  double stored[kLinkBatch];    // J, elastic energy at this step's positions
};

void link_batch_kernel(const LinkKernelContext& c, LinkBatch& b);

}  // namespace demcrete
