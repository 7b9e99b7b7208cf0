import os

# Tiny LAPACK calls (4x4 expm, eig) slow down badly with several BLAS threads on a shared machine;
# Snakemake gives each job one thread (OMP_NUM_THREADS = threads), and the tests do the same.
# Set before numpy is imported (this file is loaded before the test modules).
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest

from vtolstudy.vertigo.aero import WingCoefficients
from vtolstudy.vertigo.trim import VertigoParams


@pytest.fixture
def coef():
    """The paper's coefficient set with a chord close to the identified one."""
    return WingCoefficients(Kp=2.6, Kv=1.25, CD0=0.054, Ki=0.29, xp=0.25, xe=0.4, chord=0.54, CL_dm=1.1, Cm_dm=-0.32)


@pytest.fixture
def params():
    return VertigoParams(mass=1.6, g=9.81, rho=1.225, prop_diameter=0.5, ref_length=0.5, x_cg=0.145,
                         x_prop=0.2, k_N=0.44, eta=0.57, lift_law="linear")
