// The simulation state and the time step (SPEC 2): particles, interactions,
// walls and rigid bodies, advanced by a leapfrog scheme with Cundall damping.
// Scenarios build a Simulation, call initialise(), then step() and read results.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "core/bodies.hpp"
#include "core/interactions.hpp"
#include "core/params.hpp"
#include "core/particles.hpp"
#include "core/timers.hpp"
#include "contact/neighbour_search.hpp"

namespace demcrete {

// Cumulative energy terms since t = 0 (J), SPEC 6. Dissipations are >= 0;
// works are the energy put into the system by kinematic DEs, walls, gravity.
struct EnergyLedger {
  double damping = 0.0;        // Cundall local damping
  double friction = 0.0;       // Coulomb sliding (contacts, walls, missile, sliding links)
  double plastic = 0.0;        // link plasticity: hardening, moment, softening
  double rupture = 0.0;        // energy stored in links at the moment they break
  double boundary_work = 0.0;  // by fixed DEs with a velocity and by walls
  double gravity_work = 0.0;
  // The damping split by the regions of Simulation::damping_region (their sum is `damping`).
  std::array<double, 4> damping_by_region{};
  double dissipated() const { return damping + friction + plastic + rupture; }
};

// Energies at one instant (J).
struct EnergySnapshot {
  double kinetic = 0.0;        // DEs and rigid bodies, translation + rotation
  double elastic = 0.0;        // stored in links, contacts, wall and body contacts
  double initial_total = 0.0;  // kinetic + elastic at t = 0
  EnergyLedger ledger;
  // (E(t) + dissipated - work - E(0)) / scale, scale = max(E(0) + |work|, E(t) + dissipated).
  double balance_error() const;
};

class Simulation {
 public:
  Params params;
  ParticleStore particles;
  InteractionStore interactions;
  std::vector<Wall> walls;
  std::vector<RigidBody> bodies;
  std::vector<BodyContact> body_contacts;  // sorted by (body, particle)

  double dt = 0.0;           // s, used time step
  double dt_critical = 0.0;  // s, stability estimate (SPEC 2)
  double time = 0.0;         // s
  std::int64_t step_count = 0;
  std::int64_t rebuild_count = 0;       // neighbour lists rebuilt (DE pairs, walls and bodies)
  std::int64_t body_rebuild_count = 0;  // wall and body contact lists rebuilt alone (a wall or body moved)
  EnergyLedger energy;  // cumulative, through the end of the last step (energy_snapshot() centres it at t)
  PhaseTimers timers;

  // Creates cohesive links (if params.simulation.cohesive) and the first
  // neighbour list, estimates dt and records the initial energy.
  void initialise();
  // One time step: neighbours (when the skin is used up), interaction forces,
  // wall and body contacts, gather per DE, integrate, move walls and bodies.
  void step();

  // Moves DE p to x (m) from outside the step, once initialise() has run (a
  // scenario, a test, a script): the one way to, since the step's caches assume
  // that only its own integration moves DEs. The neighbour list, the wall and body
  // contacts and the force loop's skip caches are rebuilt before the next step's
  // forces. The move is not work in the ledger. (Before initialise(), the arrays
  // are written directly: initialise() builds everything from them.)
  void move_particle(Index p, const Vec3& x);

  // Energies of the last completed step n: kinetic (1/2) m v(n-1/2).v(n+1/2),
  // elastic at the positions x(n) its forces were computed from.
  double kinetic_energy() const { return kinetic_; }
  double elastic_energy() const { return elastic_; }
  EnergySnapshot energy_snapshot() const;
  // On several MPI ranks (docs/parallel.md) each rank holds, during the steps,
  // only the interactions of its own DEs (as `first`) and those at its border,
  // and its DEs up to date; this copies every rank's DEs (positions, velocities,
  // spins, forces and torques) into rank 0, which writes the end's outputs from
  // them. The interactions stay with their ranks: what
  // reads them counts each rank's own and sums the counts or gathers the rows
  // (the link statistics, the sections, the damage per DE). Every rank must call
  // it at the same point of the run. Nothing to do on one rank, nor while every
  // rank holds everything (after a restart, until the first step).
  void gather_des();
  // The same into every rank (positions, velocities, spins, forces and torques):
  // between samples a rank's copy of another rank's DE is up to date only if it
  // reads it in the step. For a scenario that reads DEs after every step.
  void share_des();
  // The DEs this rank steps, and the interactions of which they are `first`
  // ([begin, end) of each): on several ranks the part of the state this rank
  // holds up to date after a step, over which a statistic is counted before it
  // is summed over the ranks. Everything on one rank; after a restart, until
  // the first step (every rank holds everything), everything on rank 0 and
  // nothing elsewhere.
  std::pair<std::size_t, std::size_t> own_des() const;
  std::pair<std::size_t, std::size_t> own_interactions() const;
  // Several ranks, each stepping its share of the current DEs (from the set-up
  // on, or from the first step after a restart): a rank then holds up to date its own DEs and interactions and the
  // DEs at their other ends, and writes its piece of each VTK snapshot and
  // checkpoint.
  bool stepping_in_shares() const { return ranks_current(); }
  // At the last assignment of the shares (0 on one rank), over all ranks: the
  // interaction records sent in a step (the interactions between two ranks'
  // DEs), the DE records (the DEs another rank reads in the step, once for each
  // rank that reads them: the ends of those interactions), and the messages
  // carrying them (the wall and body contacts, shared among all ranks, are not
  // counted).
  std::size_t border_interaction_count() const { return border_interaction_records_; }
  std::size_t border_de_count() const { return border_de_records_; }
  std::size_t border_message_count() const { return border_messages_; }
  // At the builds (on several ranks): the DE records sent and the cells listed
  // (8 B each, received by every rank), over all ranks, and the builds.
  std::size_t build_de_record_count() const { return build_de_records_; }
  std::size_t build_cell_count() const { return build_cell_records_; }
  std::int64_t builds_by_share() const { return builds_by_share_; }
  // Elastic energy at the current positions, from scratch (used at t = 0).
  double compute_elastic_energy() const;
  // Bytes of the per-step arrays beyond the particle and interaction stores
  // (the apart-contact wake level per interaction), for the memory benchmarks.
  std::size_t scratch_bytes() const { return apart_wake_.capacity() * sizeof(std::uint8_t); }
  // Number of cohesive links created at t = 0 (concrete and rebar).
  std::size_t initial_link_count() const { return initial_links_; }
  // DEs per block of the force loop and the gather, for n DEs: a power of two
  // from 64 to kMaxForceBlock, about n / 32, so that a small specimen still has
  // enough blocks for two threads to share. A function of n only, never of the
  // thread count: it fixes the summation order (docs/performance.md).
  static constexpr std::size_t kMaxForceBlock = 1024;
  static std::size_t force_block_size(std::size_t n);

  // Rebar links to create at t = 0 (pairs of DE indices, first < second), set by
  // the slab builder. When empty, steel DEs whose centres are within 1e-6 of
  // touching (R_i + R_j) get a rebar link (CSV import has no bar numbers).
  std::vector<CandidatePair> rebar_pairs;

  // Optional, per DE: the region (0 to 3) whose damping ledger entry,
  // EnergyLedger::damping_by_region, takes its damping (a scenario's labels:
  // the impact's are the missile's neighbourhood, the span near the fixed
  // border and the rest). Empty: all in region 0.
  std::vector<std::uint8_t> damping_region;

 private:
  // Reads and writes the private state below (io/checkpoint.cpp): a checkpoint
  // holds everything the next step reads.
  friend struct CheckpointAccess;

  // The neighbour list when the skin is used up, else the wall and body
  // contact lists alone when a wall or body moved by it.
  void update_neighbours();
  void rebuild_neighbours();
  void rebuild_body_contacts();
  bool needs_rebuild() const;
  bool needs_body_rebuild() const;
  void mark_body_build();
  void compute_interaction_forces();
  void compute_body_contact_forces();
  void gather_forces();
  void integrate();
  // Several MPI ranks (core/decomposition.cpp, docs/parallel.md): which DEs this
  // rank steps, and the pieces each rank computed, copied to every rank. On one
  // rank they do nothing.
  void assign_ranks();
  // The candidate pairs of the list, within R_i + R_j + skin, into pair_buffer_.
  void find_candidate_pairs();
  // A build on several ranks (core/ghost_layer.cpp): the kinematics of the other
  // ranks' DEs near this rank's (the ghost layer), and the DEs it holds up to
  // date (in increasing order, and marked in fresh_); once the shares and the
  // store have changed, those of its new DEs and of the ends of its interactions
  // that it still lacks. The wall and body contacts listed by each rank, to every rank.
  std::vector<Index> share_ghost_layer();
  void fetch_new_kinematics(const std::vector<std::size_t>& old_shares);
  void gather_body_contacts(std::vector<BodyContact>& contacts);
  std::vector<std::uint8_t> fresh_;  // per DE, during a build: 1 if up to date here
  // DE records sent at the builds by share and cells listed, over all ranks.
  std::size_t build_de_records_ = 0, build_cell_records_ = 0;
  std::int64_t builds_by_share_ = 0;
  // Several ranks whose shares are of the current DEs: a build searches and reads
  // by share.
  bool ranks_current() const { return !rank_des_.empty() && rank_des_.back() == particles.size(); }
  // The store of a rank on several ranks (core/decomposition.cpp): while
  // store_is_local_, it holds the interactions of which this rank's DEs are
  // `first` (its own), after the ghost_count_ interactions of earlier ranks'
  // DEs whose `second` it steps (its ghosts), in store order; otherwise the
  // whole store (on every rank after a restart, until the first step).
  bool store_is_local_ = false;
  std::size_t ghost_count_ = 0;
  // The whole store, up to date on every rank: each keeps its own interactions and ghosts.
  void localise_store();
  // term(k) summed over this rank's own interactions k and every other rank's,
  // the same bits on every rank as one rank's deterministic_sums over the whole
  // store (several ranks, each holding its own: store_is_local_).
  double sum_in_store_blocks(const std::function<double(std::size_t)>& term) const;
  // The first shares of n DEs, at the set-up or a restart on several ranks (by DE
  // counts; an empty store of this rank's own), and none after a state read whole.
  void start_shares(std::size_t n);
  void forget_shares();
  // A build: drops all but this rank's own interactions, which it then merges.
  void keep_own_interactions();
  // After a build, the shares set anew: each rank's own interactions (with their
  // whole history) to the rank that steps their `first` DE now, then the ghosts
  // from their owners.
  void move_own_interactions(const std::vector<std::size_t>& old_shares);
  void fetch_ghosts();
  // The adjacency, the sleep cache and the border routes of a new store layout;
  // what the routes send is counted over the ranks (every rank sets them).
  void set_layout();
  void set_routes();
  void share_interaction_state();
  // After the wall and body contacts: each rank's (those of its DEs) to every rank.
  void share_body_contacts();
  void share_kinematics();
  // The rank that steps DE p (the shares assigned).
  int rank_of(Index p) const;
  std::size_t rank_begin() const { return rank_des_.empty() ? 0 : rank_des_[rank_]; }
  std::size_t rank_end() const { return rank_des_.empty() ? particles.size() : rank_des_[rank_ + 1]; }
  // Moves the walls and the rigid bodies, adds their works, and their kinetic
  // energy to `kinetic`.
  void integrate_walls_and_bodies(double& kinetic);
  void create_cohesive_links();
  // contact_margin (m): the non-linked pairs counted as contacts are those within it of touching.
  double estimate_critical_dt(double contact_margin) const;

  // Stiffness of a frictional contact between DEs p and q (SPEC 3.4), and the E it uses.
  double contact_kn(Index p, Index q) const;
  double contact_young(Index p, Index q) const;
  // delta_p of interaction k (0 unless it is or was a hardened concrete link).
  double plastic_closure_of(std::size_t k) const;

  // Seconds each block of the force loop and of the gather took at the last
  // step: how the next step shares the blocks between threads (never what they compute).
  std::vector<double> force_block_seconds_, gather_block_seconds_;
  // The first DE of each rank's share and the DE count (ranks + 1 entries): whole
  // blocks of kBlock DEs (core/parallel.hpp), so that every block sum of the step
  // is taken by one rank as on one rank; empty on one rank. Assigned at each
  // build of the list, by interaction counts; never part of the state (which
  // rank steps a DE changes no bit).
  std::vector<std::size_t> rank_des_;
  int rank_ = 0;
  // What this rank sends to each other rank after a phase of the step and
  // receives from each: for each peer, the items (interaction or DE indices) in
  // increasing order, the order both ends list them in.
  struct BorderRoute {
    std::vector<int> send_peer, recv_peer;
    std::vector<std::size_t> send_begin, recv_begin;  // peers + 1 entries
    std::vector<Index> send_item, recv_item;
  };
  // The interactions between two ranks' DEs, from the rank that steps them (its
  // DE is `first`) to the one whose gather reads them (it steps `second`).
  BorderRoute border_interactions_;
  // The DEs another rank reads in the step (the ends of the border
  // interactions), to each rank that reads them.
  BorderRoute border_des_;
  // Sends the state (history, forces, moment) of a route's interactions.
  void send_interaction_state(const BorderRoute& route);
  // Records and messages of one step's two exchanges, over all ranks.
  std::size_t border_interaction_records_ = 0, border_de_records_ = 0, border_messages_ = 0;
  // Every rank's DE forces and torques, and DE positions, velocities and spins
  // copied here since the last step.
  bool forces_shared_ = true, kinematics_shared_ = true;
  void share_all_kinematics();
  std::int64_t ranks_assigned_at_ = -1;  // rebuild_count at the assignment
  // DE p is frozen: fully fixed with no velocity and no spin (it does not move).
  // Read from the DE arrays when needed (few interactions ask: a slab's clamped
  // border), rather than stored per DE and set by a pass of its own each step.
  bool is_frozen(Index p) const {
    return particles.fixed[p] == kFullyFixed && particles.velocity[p] == Vec3::Zero() &&
           particles.angular_velocity[p] == Vec3::Zero();
  }
  // A cache of the force loop, never part of the state (docs/performance.md):
  // per interaction, 0, or a contact found apart and at rest (no force, shear
  // or moment) whose gap g was such that it stays apart while the largest DE
  // displacement since the last build, max_displacement_, is below
  // apart_wake_[k] units of (skin/2)/255 (at most the displacement then plus g/2, rounded
  // down): until then the loop leaves it out without reading it. Reset at every
  // build of the list (move_particle() forces one); all zeros gives the same results, only slower, so a
  // checkpoint need not hold it. The unit: the list is rebuilt before
  // max_displacement_ passes skin/2.
  std::vector<std::uint8_t> apart_wake_;
  double skin_ = 0.0;
  double tan_friction_ = 0.0;  // tan(phi) of concrete
  std::vector<Vec3> body_position_at_build_;
  std::vector<double> body_rotation_since_build_;  // rad, bound on the rotation angle
  std::vector<Vec3> wall_point_at_build_;
  double max_displacement_ = 0.0;  // m, bound on the largest DE displacement since the last build
  double max_displacement_bodies_ = 0.0;  // m, the same since the last build of the wall and body contacts
  double kinetic_ = 0.0;
  EnergyLedger half_step_ahead_;  // part of the last step's works that lies past t
  double elastic_ = 0.0;
  double initial_energy_ = 0.0;
  std::size_t initial_links_ = 0;
  std::vector<CandidatePair> pair_buffer_;
  bool initialised_ = false;
  bool first_evaluation_ = true;
  bool rebuild_requested_ = false;
};

// Hands the memory freed in the middle of the heap back to the system (glibc's
// malloc_trim; C++ alone keeps it resident), after a set-up or a read whose
// transient arrays the steps do not need.
void release_freed_memory();

}  // namespace demcrete
