"""The memory layouts shared by the compiled callback and the Python side that fills them."""

from __future__ import annotations

# --- program op codes: rows of (kind, frame kind, frame id, param offset, grid offset,
# signal offset: the column of the run's signal rows the op writes, or -1) ---
JAC, TASK, REPEL, APPLY, JOINT, DAMP, GRAV, LIMIT, VAR, CLEAR, PUSH = range(1, 12)
OP_WIDTH = 6
SITE, BODY = 0, 1

# --- per-data context (int64 slots) --------------------------------------------------------
(C_QPOS, C_QVEL, C_CTRL, C_SITE_XPOS, C_SITE_XMAT, C_XPOS, C_XMAT, C_SUBCOM, C_XANCHOR,
 C_XAXIS, C_WARN, C_SCRATCH, C_RUN, C_LASTROW, C_BIAS, C_PASSIVE, C_XFRC, C_XIPOS,
 C_VIEW, C_VIEWDATA, C_VIEWMODEL) = range(21)
CTX_SIZE = 21
# C_VIEW: the context of the controller's own data (0: none), which the callback brings to the
# noisy state (or the controller's model) with mj_fwdPosition before the program runs

# --- per-run table (int64 slots; R_VMAX2 holds the bits of a float64) ------------------------
(R_NV, R_NSTEP, R_NBATCH, R_NFRAME, R_Q, R_DQ, R_TAU, R_P, R_R, R_SAT, R_STATUS, R_FRAMES,
 R_EPISODES, R_VMAX2, R_CTRLIDX, R_NU, R_SIG, R_NSIG) = range(18)
RUN_SIZE = 18
EPISODE_WIDTH = 6  # ops, number of ops, params, grid, noise (0: none), 1: the controller's view

# a VariableTaskImpedance's damping: from a grid of matrices, or c(t) times Lambda^(1/2)
VAR_GRID, VAR_INERTIA = 0, 1

# status codes per episode: (rows kept, code)
OK, BAD_TORQUE, BAD_VELOCITY, BAD_ACCELERATION = 0, 1, 2, 3

REGISTRY_SLOTS = 256
BADQACC = 5  # mjtWarning.mjWARN_BADQACC, checked against mujoco when compiling
