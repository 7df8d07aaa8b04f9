# Sourced by the MPI benchmarks that may run more ranks than cores and count
# rather than time (mpi_border.sh, mpi_build.sh, mpi_memory.sh): mpirun as root
# and oversubscribed, idle threads asleep rather than spinning, and a scratch
# folder $work removed at exit.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_WAIT_POLICY=PASSIVE
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
