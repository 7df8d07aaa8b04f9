// The scenario types by name (SPEC 5, 7), one line each:
//   DEMCRETE_SCENARIO_TYPE(name, prepare function, check function or nullptr)
// Included twice, as LAMMPS's style headers are: by io/scenario_schema.cpp, which
// reads only the names (simulation.type's choices, and so `demcrete run --keys`),
// and by scenario/types.cpp, which builds the table of runners (`demcrete run`
// and `run --check`). No include guard: each includer defines the macro first.
// A new type is its file (prepare_X, check_X), its line here, its test and its
// section in docs/model.md.
DEMCRETE_SCENARIO_TYPE(free, prepare_free, check_free)                 // scenario/free.cpp
DEMCRETE_SCENARIO_TYPE(impact, prepare_impact, check_impact)           // scenario/impact.cpp
DEMCRETE_SCENARIO_TYPE(uniaxial, prepare_uniaxial, nullptr)            // scenario/specimens.cpp
DEMCRETE_SCENARIO_TYPE(hydrostatic, prepare_hydrostatic, nullptr)      // scenario/specimens.cpp
DEMCRETE_SCENARIO_TYPE(tension, prepare_tension, check_tension)        // scenario/specimens.cpp
DEMCRETE_SCENARIO_TYPE(oedometric, prepare_oedometric, nullptr)        // scenario/specimens.cpp
