#!/bin/bash
# A triaxlab sweep on a Slurm cluster: one MPI rank per core, rank 0 hands out the cases and
# writes every result into the output folder (only rank 0 writes there, so the folder need
# not be shared; the sweep file and its base config must be readable on every node).
#
#   sbatch --nodes=4 --ntasks-per-node=32 resources/slurm/sweep.sbatch \
#          resources/sweeps/paper-fig10-phi-vs-mu.json /scratch/$USER/fig10
#
# Submitting the same command again after a time-out or a crash resumes: cases already in the
# output folder (same configuration hash) are not run again.
#
# Cost: cases x confining stresses x steps x particles / (particle-steps per second per core).
# A paper-preset test at 200 kPa (2,813 spheres, 10 % axial strain) takes 3.6e4 steps (1.0e8
# particle-steps, 22 s on one core of the 2-core VM the README measures on) at G = 1e8 Pa and
# about 3 times that at G = 1e9 Pa (the time step shrinks as 1/sqrt(G)).
#SBATCH --job-name=triaxlab-sweep
#SBATCH --time=04:00:00
#SBATCH --ntasks=16
#SBATCH --cpus-per-task=1
#SBATCH --output=triaxlab-sweep-%j.log
set -euo pipefail
sweep=${1:?usage: sbatch sweep.sbatch SWEEP.json OUT_DIR}
out=${2:?usage: sbatch sweep.sbatch SWEEP.json OUT_DIR}
# module load openmpi   # if the cluster provides MPI through modules
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
srun --mpi=pmix triaxlab-cli sweep "$sweep" --out "$out" --cores "${SLURM_CPUS_PER_TASK:-1}" --no-plots
# Plots need Qt; draw them once at the end (on a node with the full build, or later anywhere).
triaxlab-cli sweep-report "$out" || true
