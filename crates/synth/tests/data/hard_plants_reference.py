#!/usr/bin/env python3
"""Reference γ_opt for the four hard plants of `crates/synth/tests/hinf_hard_plants.rs`.

A one-off measurement: CI does not run this script (it has no Python); the Rust test carries
the plants and the numbers printed here. Run it from the repository root with

    python3 -m venv /tmp/hpvenv
    /tmp/hpvenv/bin/pip install numpy scipy slycot control cvxpy clarabel
    /tmp/hpvenv/bin/python crates/synth/tests/data/hard_plants_reference.py \
        > crates/synth/tests/data/hard_plants_reference.out

(measured with numpy 2.4.6, scipy 1.17.1, slycot 0.7.1, control 0.10.2, cvxpy 1.9.3,
Clarabel). It prints, for each plant, the assumption checks A1–A4, γ_opt by three routes
that share no code:

  (a) SLICOT SB10AD through slycot (job=1: bisection on γ; SB10AD's own test is the
      Glover–Doyle formulas plus closed-loop stability of the central controller);
  (b) a Riccati bisection written here: the plant normalised to D12 = [0; I], D21 = [0 I],
      D22 = 0 (orthogonal maps on z and w, invertible ones on u and y, which leave γ_opt
      unchanged), the state diagonally balanced, and the Glover–Doyle (1988) conditions for
      general D11 (Zhou–Doyle–Glover, Robust and Optimal Control, Thm 17.1): γ above the
      D11 bound, both Hamiltonians with no eigenvalue on the axis (|Re λ| ≤ 1e-9 |λ| is
      treated as on the axis), X, Y ≥ 0 from the ordered Schur form, ρ(XY) < γ²;
  (c) the Gahinet–Apkarian projected bounded-real LMIs solved by cvxpy/Clarabel, minimising
      γ directly (the LMI set is closed and strictly feasible for large γ, so its minimum is
      the infimum γ_opt);

and a proof of the upper side: a stabilising controller whose closed-loop H∞ norm (checked
by python-control's `norm(p='inf')` and by a dense frequency sweep written here) is at most
1.001 γ_ref. For plant 4, whose γ_opt is 0, controllers at γ = 1e-2, 1e-4, 1e-6 are shown
to have closed-loop norms below γ.

Finally it prints the Rust plant constructors (17 significant digits) pasted into the test.
"""

import math
import sys

import numpy as np
import scipy.linalg as sla

np.set_printoptions(linewidth=160, precision=6)


# ---------------------------------------------------------------------------------------------
# Plants. Each returns (A, B, C, D, nmeas, ncon, description); last ncon inputs are controls,
# last nmeas outputs are measurements (hinfsyn's partition).


def series(g1, g2):
    """State space of g2 ∘ g1 (u → g1 → g2): states [x1; x2]."""
    a1, b1, c1, d1 = g1
    a2, b2, c2, d2 = g2
    n1, n2 = a1.shape[0], a2.shape[0]
    a = np.block([[a1, np.zeros((n1, n2))], [b2 @ c1, a2]])
    b = np.vstack([b1, b2 @ d1])
    c = np.hstack([d2 @ c1, c2])
    d = d2 @ d1
    return a, b, c, d


def plant_quadruple_tank():
    """Johansson's quadruple tank, minimum-phase setting, at an operating point of our own
    (valve splits γ1 = 0.65, γ2 = 0.70, pump voltages 3.0 V and 3.2 V), mixed sensitivity
    as MATLAB's augw: z1 = Ws (w − G u), z2 = Wu u, z3 = Wt G u, y = w − G u."""
    g = 981.0
    area = np.array([28.0, 32.0, 28.0, 32.0])  # cm²
    hole = np.array([0.071, 0.057, 0.071, 0.057])  # cm²
    kc = 0.5  # V/cm
    k1, k2 = 3.33, 3.35  # cm³/(V s)
    g1, g2 = 0.65, 0.70
    v1, v2 = 3.0, 3.2
    # Steady state: outflow a_i sqrt(2 g h_i) equals inflow.
    q3 = (1 - g2) * k2 * v2
    q4 = (1 - g1) * k1 * v1
    q1 = g1 * k1 * v1 + q3
    q2 = g2 * k2 * v2 + q4
    q = np.array([q1, q2, q3, q4])
    h = (q / hole) ** 2 / (2 * g)
    t = area / hole * np.sqrt(2 * h / g)
    a = np.diag(-1.0 / t)
    a[0, 2] = area[2] / (area[0] * t[2])
    a[1, 3] = area[3] / (area[1] * t[3])
    b = np.array(
        [
            [g1 * k1 / area[0], 0.0],
            [0.0, g2 * k2 / area[1]],
            [0.0, (1 - g2) * k2 / area[2]],
            [(1 - g1) * k1 / area[3], 0.0],
        ]
    )
    c = np.array([[kc, 0, 0, 0], [0, kc, 0, 0]])
    # Weights (diagonal, first order): Ws_i = k (s + z)/(s + p) realised as
    # ẋ = -p x + e, out = k (z - p) x + k e.
    ws = [(0.1, 1.0, 1e-3), (0.1, 0.8, 0.8e-3)]  # Ws1 = 100(s+1)/(1000s+1), Ws2 = 80(s+0.8)/(800s+0.8)
    wt = [(10.0, 0.01, 1.0), (10.0, 0.012, 1.2)]  # Wt1 = (10s+0.1)/(s+1), Wt2 = (10s+0.12)/(s+1.2)
    wu = 0.01
    n = 4
    # States: [x_G (4); x_Ws (2); x_Wt (2)]. Inputs: [w (2); u (2)].
    A = np.zeros((8, 8))
    B = np.zeros((8, 4))
    C = np.zeros((8, 8))
    D = np.zeros((8, 4))
    A[:4, :4] = a
    B[:4, 2:] = b
    for i, (k, z, p) in enumerate(ws):
        s = n + i
        # e_i = w_i − (C x_G)_i
        A[s, s] = -p
        A[s, :4] = -c[i]
        B[s, i] = 1.0
        C[i, s] = k * (z - p)
        C[i, :4] = -k * c[i]
        D[i, i] = k
    for i in range(2):
        C[2 + i, :] = 0.0
        D[2 + i, 2 + i] = wu
    for i, (k, z, p) in enumerate(wt):
        s = n + 2 + i
        A[s, s] = -p
        A[s, :4] = c[i]
        C[4 + i, s] = k * (z - p)
        C[4 + i, :4] = k * c[i]
    for i in range(2):
        C[6 + i, :4] = -c[i]
        D[6 + i, i] = 1.0
    desc = "quadruple tank (Johansson, minimum phase, γ1=0.65, γ2=0.70), augw mixed sensitivity"
    return A, B, C, D, 2, 2, desc, dict(tank_T=t, tank_h=h)


def plant_slow_servo():
    """Antenna-azimuth-like DC servo: θ̇ = −1e-5 θ + ω (position integrator leaked to −1e-5),
    ω̇ = −0.12 ω + u + d (big inertia, τ ≈ 8.3 s), quasi-integral performance weight
    Ws = (0.5 s + 0.01)/(s + 2e-7) on the tracking error e = −θ; w = [d; n],
    z = [Ws e; 10 u], y = θ + 1e-4 n (an encoder with 1e-4 rad resolution)."""
    A = np.array(
        [
            [-1e-5, 1.0, 0.0],
            [0.0, -0.12, 0.0],
            [-1.0, 0.0, -2e-7],
        ]
    )
    kw, zw, pw = 0.5, 0.02, 2e-7  # Ws = kw (s + zw)/(s + pw)
    B = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    C = np.array(
        [
            [-kw, 0.0, kw * (zw - pw)],
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
        ]
    )
    D = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 10.0], [0.0, 1e-4, 0.0]])
    desc = "slow DC servo, poles -2e-7 (weight), -1e-5 (leaky integrator), -0.12 (inertia)"
    return A, B, C, D, 1, 1, desc, {}


def plant_suspension(kh=1.0, zh=0.5, ka=1.0, wu=0.2, tire=10.0, load=100.0):
    """Quarter car with a fast force actuator, a quasi-integral ride-height weight, a comfort
    weight on body acceleration and a coloured road. Units: m, m/s, kN, s.
    States: x1 = zs − zu, x2 = żs, x3 = zu − zr, x4 = żu, x5 = F (kN),
    x6 = road velocity filter, x7 = ride-height weight, x8 = comfort weight.
    w = [road white noise, load force (100 N), n1, n2], u = actuator command (kN);
    W_acc = (s + 20)/(s + 60), W_h = (s + 0.5)/(s + 2.6e-4);
    z = [W_acc a_s; W_h (zs − zu); 10 (zu − zr); 0.2 u]; y = [zs − zu + 1e-3 n1;
    a_s/10 + 1e-3 n2] (suspension travel sensor, body accelerometer scaled to 10 m/s²)."""
    ms, mu = 290.0, 59.0  # kg
    ks, bs, kt = 16812.0, 1000.0, 190000.0  # N/m, N s/m, N/m
    tau = 1e-3  # actuator time constant (s): pole −1e3
    road_pole = 6.0  # road velocity colouring (vehicle speed × spatial cutoff), rad/s
    road_gain = 0.05
    ph = 2.6e-4  # ride-height weight W_h = kh (s + zh)/(s + ph): quasi-integral
    za, pa = 20.0, 60.0  # W_acc = ka (s + 20)/(s + 60)
    # body acceleration a_s = (−ks x1 − bs (x2 − x4) + 1000 F + 1000 d)/ms
    acc = np.zeros(8)
    acc[0] = -ks / ms
    acc[1] = -bs / ms
    acc[3] = bs / ms
    acc[4] = 1000.0 / ms
    acc_d = load / ms  # load force on the body (input unit `load` N)
    A = np.zeros((8, 8))
    B = np.zeros((8, 5))
    A[0, 1] = 1.0
    A[0, 3] = -1.0
    A[1, :] = acc
    B[1, 1] = acc_d
    A[2, 3] = 1.0
    A[2, 5] = -1.0  # ż_r = x6
    A[3, 0] = ks / mu
    A[3, 1] = bs / mu
    A[3, 3] = -bs / mu
    A[3, 2] = -kt / mu
    A[3, 4] = -1000.0 / mu
    A[4, 4] = -1.0 / tau
    B[4, 4] = 1.0 / tau
    A[5, 5] = -road_pole
    B[5, 0] = road_pole * road_gain
    A[6, 6] = -ph
    A[6, 0] = 1.0
    A[7, 7] = -pa
    A[7, :] += acc
    B[7, 1] = acc_d
    C = np.zeros((6, 8))
    D = np.zeros((6, 5))
    # z1 = W_acc a_s = ka (za − pa) x8 + ka a_s
    C[0, 7] = ka * (za - pa)
    C[0, :] += ka * acc
    D[0, 1] = ka * acc_d
    # z2 = W_h x1 = kh (zh − ph) x7 + kh x1
    C[1, 6] = kh * (zh - ph)
    C[1, 0] += kh
    C[2, 2] = tire
    D[3, 4] = wu
    C[4, 0] = 1.0
    D[4, 2] = 1e-3
    C[5, :] = acc / 10.0
    D[5, 1] = acc_d / 10.0
    D[5, 3] = 1e-3
    desc = "active suspension quarter car + actuator + weights, poles -2.6e-4 .. -1e3, D21 = 1e-3"
    return A, B, C, D, 2, 1, desc, {}


def plant_zero_optimum():
    """ẋ = −2x + w + u, z = x + u, y = x + w: with nz = nu = nw = ny = 1 and both
    G12 = (s+3)/(s+2), G21 = (s+3)/(s+2) minimum phase and biproper, the Youla parameter
    Q = −G11/(G12 G21) = −(s+2)/(s+3)² is stable and proper, so T_zw = G11 + G12 Q G21 = 0:
    γ_opt = 0 (attained)."""
    A = np.array([[-2.0]])
    B = np.array([[1.0, 1.0]])
    C = np.array([[1.0], [1.0]])
    D = np.array([[0.0, 1.0], [1.0, 0.0]])
    desc = "1-state exact disturbance cancellation, γ_opt = 0"
    return A, B, C, D, 1, 1, desc, {}


# ---------------------------------------------------------------------------------------------
# Partition helpers.


def parts(A, B, C, D, nmeas, ncon):
    nw = B.shape[1] - ncon
    nz = C.shape[0] - nmeas
    return dict(
        A=A,
        B1=B[:, :nw],
        B2=B[:, nw:],
        C1=C[:nz],
        C2=C[nz:],
        D11=D[:nz, :nw],
        D12=D[:nz, nw:],
        D21=D[nz:, :nw],
        D22=D[nz:, nw:],
    )


def null_space(m, tol=1e-12):
    u, s, vt = np.linalg.svd(m)
    rank = int(np.sum(s > tol * max(1.0, s[0] if s.size else 0.0)))
    return vt[rank:].T


def check_assumptions(p):
    """A1–A4. Returns a list of text lines. Raises on failure."""
    A, B1, B2, C1, C2 = p["A"], p["B1"], p["B2"], p["C1"], p["C2"]
    D12, D21 = p["D12"], p["D21"]
    n = A.shape[0]
    out = []
    lam = np.linalg.eigvals(A)
    out.append(f"  poles: {np.sort_complex(lam)}")
    # A1: PBH on closed-RHP modes.
    worst_c, worst_o = np.inf, np.inf
    for l in lam:
        if l.real >= 0:
            worst_c = min(worst_c, np.linalg.svd(np.hstack([A - l * np.eye(n), B2]), compute_uv=False)[-1])
            worst_o = min(worst_o, np.linalg.svd(np.vstack([A - l * np.eye(n), C2]), compute_uv=False)[-1])
    out.append(
        f"  A1: {'A is Hurwitz, (A,B2) stabilisable and (C2,A) detectable trivially' if worst_c == np.inf else f'min PBH σ {worst_c:.3e} / {worst_o:.3e}'}"
    )
    assert worst_c > 1e-9 and worst_o > 1e-9
    s12 = np.linalg.svd(D12, compute_uv=False)
    s21 = np.linalg.svd(D21, compute_uv=False)
    out.append(f"  A2: σ(D12) = {s12}, σ(D21) = {s21} (full column / row rank)")
    assert s12.min() > 0 and s21.min() > 0 and D12.shape[0] >= D12.shape[1] and D21.shape[1] >= D21.shape[0]
    # A3: zeros of [A − sI, B2; C1, D12] = unobservable modes of (A − B2 D12⁺ C1, D12⊥ᵀ C1).
    d12p = np.linalg.pinv(D12)
    perp = null_space(D12.T)
    at = A - B2 @ d12p @ C1
    ct = perp.T @ C1
    zeros3 = invariant_modes(at, ct)
    # A4 (dual): uncontrollable modes of (A − B1 D21⁺ C2, B1 D21⊥).
    d21p = np.linalg.pinv(D21)
    perp = null_space(D21)
    ah = A - B1 @ d21p @ C2
    bh = B1 @ perp
    zeros4 = invariant_modes(ah.T, bh.T)
    for name, zs in (("A3", zeros3), ("A4", zeros4)):
        if zs:
            m = min(abs(z.real) for z in zs)
            out.append(f"  {name}: invariant zeros {np.array(zs)}; min |Re| = {m:.3e} (off the axis)")
            assert m > 1e-12
        else:
            out.append(f"  {name}: no invariant zeros")
    return out


def invariant_modes(a, c, tol=1e-8):
    """Eigenvalues λ of a with [a − λI; c] rank deficient (unobservable modes)."""
    n = a.shape[0]
    res = []
    for l in np.linalg.eigvals(a):
        m = np.vstack([a - l * np.eye(n), c]) if c.size else a - l * np.eye(n)
        s = np.linalg.svd(m, compute_uv=False)
        scale = max(1.0, np.linalg.norm(a, 2), np.linalg.norm(c, 2) if c.size else 0.0)
        if s[-1] <= tol * scale:
            res.append(l)
    return res


# ---------------------------------------------------------------------------------------------
# Route (b): normalisation, balancing and the Glover–Doyle test.


def normalise(p):
    """z̃ = Θ z (orthogonal), w = Φ w̃ (orthogonal), u = Ru⁻¹ ũ, ỹ = Ly⁻¹ y; D22 dropped."""
    nz, nu = p["D12"].shape
    ny, nw = p["D21"].shape
    q, _ = np.linalg.qr(p["D12"], mode="complete")
    theta = np.hstack([q[:, nu:], q[:, :nu]]).T
    ru = (theta @ p["D12"])[nz - nu :]
    q, _ = np.linalg.qr(p["D21"].T, mode="complete")
    phi = np.hstack([q[:, ny:], q[:, :ny]])
    ly = (p["D21"] @ phi)[:, nw - ny :]
    rui = np.linalg.inv(ru)
    lyi = np.linalg.inv(ly)
    n = dict(
        A=p["A"],
        B1=p["B1"] @ phi,
        B2=p["B2"] @ rui,
        C1=theta @ p["C1"],
        C2=lyi @ p["C2"],
        D11=theta @ p["D11"] @ phi,
        D12=theta @ p["D12"] @ rui,
        D21=lyi @ p["D21"] @ phi,
        D22=np.zeros((ny, nu)),
    )
    n["D12"][np.abs(n["D12"]) < 1e-15] = 0.0
    n["D21"][np.abs(n["D21"]) < 1e-15] = 0.0
    assert np.allclose(n["D12"], np.vstack([np.zeros((nz - nu, nu)), np.eye(nu)]), atol=1e-12)
    assert np.allclose(n["D21"], np.hstack([np.zeros((ny, nw - ny)), np.eye(ny)]), atol=1e-12)
    return n, dict(theta=theta, phi=phi, rui=rui, lyi=lyi)


def balance(p, sweeps=50):
    """Diagonal similarity x = T x̃ (powers of 2) balancing the state rows [A B] against the
    state columns [A; C] of the system matrix (Osborne's iteration restricted to the states;
    scipy's matrix_balance on A alone runs away on reducible, nearly triangular A)."""
    A = p["A"].copy()
    B = np.hstack([p["B1"], p["B2"]])
    C = np.vstack([p["C1"], p["C2"]])
    n = A.shape[0]
    t = np.ones(n)
    for _ in range(sweeps):
        changed = False
        for i in range(n):
            off = np.abs(A[i]).sum() - abs(A[i, i]) + np.abs(B[i]).sum()
            col = np.abs(A[:, i]).sum() - abs(A[i, i]) + np.abs(C[:, i]).sum()
            if off == 0 or col == 0:
                continue
            f = 2.0 ** round(math.log2(math.sqrt(off / col)))
            if f != 1.0:
                A[i, :] /= f
                B[i, :] /= f
                A[:, i] *= f
                C[:, i] *= f
                t[i] *= f
                changed = True
        if not changed:
            break
    q = dict(p)
    ti = 1.0 / t
    q["A"] = (p["A"] * t[None, :]) * ti[:, None]
    q["B1"] = p["B1"] * ti[:, None]
    q["B2"] = p["B2"] * ti[:, None]
    q["C1"] = p["C1"] * t[None, :]
    q["C2"] = p["C2"] * t[None, :]
    return q, t


def d11_bound(p):
    nz, nu = p["D12"].shape
    ny, nw = p["D21"].shape
    d = p["D11"]
    b1 = np.linalg.norm(d[: nz - nu, :], 2) if nz > nu else 0.0
    b2 = np.linalg.norm(d[:, : nw - ny], 2) if nw > ny else 0.0
    return max(b1, b2)


AXIS_REL = 1e-9


def stable_subspace(h, n):
    """X = Z21 Z11⁻¹ from the ordered real Schur form, or a reason why not."""
    lam = np.linalg.eigvals(h)
    axis = np.abs(lam.real) <= AXIS_REL * np.maximum(np.abs(lam), 1e-300)
    if np.any(axis):
        return None, f"Hamiltonian eigenvalue on the axis ({lam[axis][0]:.3e})"
    try:
        t, z, sdim = sla.schur(h, sort="lhp")
    except np.linalg.LinAlgError as e:  # rounding moved an eigenvalue across the axis
        return None, f"ordered Schur: {e}"
    if sdim != n:
        return None, f"{sdim} stable eigenvalues, not {n}"
    z11, z21 = z[:n, :n], z[n:, :n]
    if np.linalg.cond(z11) > 1e14:
        return None, "Z11 singular"
    x = np.linalg.solve(z11.T, z21.T).T
    x = 0.5 * (x + x.T)
    return x, None


def riccati_test(p, gamma):
    """Glover–Doyle conditions at γ for a normalised plant. Returns (ok, reason, X, Y)."""
    A, B1, B2, C1, C2, D11 = p["A"], p["B1"], p["B2"], p["C1"], p["C2"], p["D11"]
    n = A.shape[0]
    nz, nu = p["D12"].shape
    ny, nw = p["D21"].shape
    if gamma <= d11_bound(p) * (1 + 1e-12):
        return False, "γ below the D11 bound", None, None
    B = np.hstack([B1, B2])
    C = np.vstack([C1, C2])
    d1dot = np.hstack([D11, p["D12"]])
    r = d1dot.T @ d1dot - sla.block_diag(gamma**2 * np.eye(nw), np.zeros((nu, nu)))
    hx = np.block([[A, np.zeros((n, n))], [-C1.T @ C1, -A.T]]) - np.vstack([B, -C1.T @ d1dot]) @ np.linalg.solve(
        r, np.hstack([d1dot.T @ C1, B.T])
    )
    ddot1 = np.vstack([D11, p["D21"]])
    rt = ddot1 @ ddot1.T - sla.block_diag(gamma**2 * np.eye(nz), np.zeros((ny, ny)))
    hy = np.block([[A.T, np.zeros((n, n))], [-B1 @ B1.T, -A]]) - np.vstack([C.T, -B1 @ ddot1.T]) @ np.linalg.solve(
        rt, np.hstack([ddot1 @ B1.T, C])
    )
    x, why = stable_subspace(hx, n)
    if x is None:
        return False, "X: " + why, None, None
    y, why = stable_subspace(hy, n)
    if y is None:
        return False, "Y: " + why, x, None
    ex = np.linalg.eigvalsh(x)
    ey = np.linalg.eigvalsh(y)
    if ex.min() < -1e-10 * max(1.0, abs(ex).max()):
        return False, f"X not ≥ 0 ({ex.min():.3e})", x, y
    if ey.min() < -1e-10 * max(1.0, abs(ey).max()):
        return False, f"Y not ≥ 0 ({ey.min():.3e})", x, y
    rho = max(abs(np.linalg.eigvals(x @ y)))
    if rho >= gamma**2:
        return False, f"ρ(XY)/γ² = {rho / gamma**2:.6f}", x, y
    return True, f"ρ(XY)/γ² = {rho / gamma**2:.6f}", x, y


def riccati_bisection(p, rel=1e-10, floor=1e-12):
    lo = d11_bound(p)
    hi = max(1.0, 2 * lo)
    while not riccati_test(p, hi)[0]:
        lo = hi
        hi *= 4
        assert hi < 1e12
    if lo == 0.0:
        lo = hi
        while lo > floor and riccati_test(p, lo)[0]:
            hi = lo
            lo /= 10
        if lo <= floor:
            return 0.0, hi
    while hi - lo > rel * hi:
        mid = math.sqrt(lo * hi) if lo > 0 else 0.5 * hi
        if riccati_test(p, mid)[0]:
            hi = mid
        else:
            lo = mid
    return hi, lo


def central_controller_d11_zero(p, gamma):
    """Glover–Doyle central controller for a normalised plant with D11 = 0, D22 = 0
    (cross terms D12ᵀC1 and B1D21ᵀ allowed):
    u = F x̂, x̂' = A x̂ + B1 γ⁻²B1ᵀX x̂ + B2 u + Z L (C2 x̂ + D21 γ⁻²B1ᵀX x̂ − y)."""
    ok, why, x, y = riccati_test(p, gamma)
    assert ok, why
    A, B1, B2, C1, C2 = p["A"], p["B1"], p["B2"], p["C1"], p["C2"]
    assert np.abs(p["D11"]).max() == 0.0
    F = -(B2.T @ x + p["D12"].T @ C1)
    L = -(y @ C2.T + B1 @ p["D21"].T)
    Z = np.linalg.inv(np.eye(A.shape[0]) - y @ x / gamma**2)
    ak = A + B1 @ B1.T @ x / gamma**2 + B2 @ F + Z @ L @ (C2 + p["D21"] @ B1.T @ x / gamma**2)
    bk = -Z @ L
    ck = F
    dk = np.zeros((F.shape[0], C2.shape[0]))
    return ak, bk, ck, dk


def to_user(k, maps, scale):
    """Controller for the normalised, balanced plant → user's signals (state map x = T x̃ does
    not change the controller; ũ = K̃ ỹ with u = Ru⁻¹ ũ, ỹ = Ly⁻¹ y)."""
    ak, bk, ck, dk = k
    return ak, bk @ maps["lyi"], maps["rui"] @ ck, maps["rui"] @ dk @ maps["lyi"]


# ---------------------------------------------------------------------------------------------
# Route (a): SB10AD.


def sb10ad_gamma(A, B, C, D, nmeas, ncon, gamma0):
    import slycot

    n, m, np_ = A.shape[0], B.shape[1], C.shape[0]
    res = slycot.sb10ad(n, m, np_, ncon, nmeas, gamma0, A, B, C, D, job=1, gtol=1e-12)
    return res[0], res[1:5]


def sb10ad_controller(A, B, C, D, nmeas, ncon, gamma):
    import slycot

    n, m, np_ = A.shape[0], B.shape[1], C.shape[0]
    res = slycot.sb10ad(n, m, np_, ncon, nmeas, gamma, A, B, C, D, job=4)
    return res[1:5]


# ---------------------------------------------------------------------------------------------
# Route (c): LMIs.


def lmi_gamma(p):
    import cvxpy as cp

    A, B1, B2, C1, C2 = p["A"], p["B1"], p["B2"], p["C1"], p["C2"]
    D11, D12, D21 = p["D11"], p["D12"], p["D21"]
    n = A.shape[0]
    nz, nw = D11.shape
    R = cp.Variable((n, n), symmetric=True)
    S = cp.Variable((n, n), symmetric=True)
    g = cp.Variable()
    nr = null_space(np.hstack([B2.T, D12.T]))  # (n + nz) × k
    ns = null_space(np.hstack([C2, D21]))  # (n + nw) × k'
    Pr = sla.block_diag(nr, np.eye(nw))
    Ps = sla.block_diag(ns, np.eye(nz))
    Mr = cp.bmat(
        [
            [A @ R + R @ A.T, R @ C1.T, B1],
            [C1 @ R, -g * np.eye(nz), D11],
            [B1.T, D11.T, -g * np.eye(nw)],
        ]
    )
    Ms = cp.bmat(
        [
            [A.T @ S + S @ A, S @ B1, C1.T],
            [B1.T @ S, -g * np.eye(nw), D11.T],
            [C1, D11, -g * np.eye(nz)],
        ]
    )
    Lr = Pr.T @ Mr @ Pr
    Ls = Ps.T @ Ms @ Ps
    cons = [
        0.5 * (Lr + Lr.T) << 0,
        0.5 * (Ls + Ls.T) << 0,
        cp.bmat([[R, np.eye(n)], [np.eye(n), S]]) >> 0,
    ]
    prob = cp.Problem(cp.Minimize(g), cons)
    prob.solve(
        solver=cp.CLARABEL,
        tol_gap_abs=1e-12,
        tol_gap_rel=1e-12,
        tol_feas=1e-12,
        tol_ktratio=1e-10,
        max_iter=500,
    )
    return g.value, prob.status, prob.solver_stats


# ---------------------------------------------------------------------------------------------
# Closed loop and norms.


def lft_lower(A, B, C, D, nmeas, ncon, k):
    ak, bk, ck, dk = k
    pp = parts(A, B, C, D, nmeas, ncon)
    assert np.abs(pp["D22"]).max() == 0.0
    a = np.block([[pp["A"] + pp["B2"] @ dk @ pp["C2"], pp["B2"] @ ck], [bk @ pp["C2"], ak]])
    b = np.vstack([pp["B1"] + pp["B2"] @ dk @ pp["D21"], bk @ pp["D21"]])
    c = np.hstack([pp["C1"] + pp["D12"] @ dk @ pp["C2"], pp["D12"] @ ck])
    d = pp["D11"] + pp["D12"] @ dk @ pp["D21"]
    return a, b, c, d


def sweep_norm(a, b, c, d, lo=1e-9, hi=1e6, points=4000):
    """Dense log sweep of σ̄(G(jω)) plus a golden refinement around the peak."""
    n = a.shape[0]
    w = np.concatenate([[0.0], np.logspace(math.log10(lo), math.log10(hi), points)])
    # Hessenberg-free but robust: solve per frequency.
    def sig(om):
        g = c @ np.linalg.solve(1j * om * np.eye(n) - a, b) + d
        return np.linalg.svd(g, compute_uv=False)[0]

    vals = np.array([sig(x) for x in w])
    k = int(np.argmax(vals))
    best, wbest = vals[k], w[k]
    if 0 < k < len(w) - 1:
        l, r = w[k - 1], w[k + 1]
        for _ in range(100):
            m1 = l + 0.382 * (r - l)
            m2 = l + 0.618 * (r - l)
            if sig(m1) > sig(m2):
                r = m2
            else:
                l = m1
        om = 0.5 * (l + r)
        if sig(om) > best:
            best, wbest = sig(om), om
    return max(best, np.linalg.svd(d, compute_uv=False)[0] if d.size else 0.0), wbest


def control_norm(a, b, c, d):
    import control

    return control.norm(control.ss(a, b, c, d), p="inf", tol=1e-10)


# ---------------------------------------------------------------------------------------------
# Rust output.


def rust_literal(v):
    """17 significant digits (round-trips exactly); integers keep a `.0`."""
    if v == 0.0:
        return "0.0"
    return f"{v:.16e}"


def rust_plant(fn_name, doc, A, B, C, D):
    lines = [f"/// {l}" if l else "///" for l in doc.splitlines()]
    lines.append(f"fn {fn_name}() -> StateSpace {{")
    for name, m in (("a", A), ("b", B), ("c", C), ("d", D)):
        rows, cols = m.shape
        lines.append(f"    let {name} = mat({rows}, {cols}, &[")
        for i in range(rows):
            lines.append("        " + ", ".join(rust_literal(v) for v in m[i]) + ",")
        lines.append("    ]);")
    lines.append("    StateSpace::new(a, b, c, d).unwrap()")
    lines.append("}")
    return "\n".join(lines)


def main():
    plants = [plant_quadruple_tank(), plant_slow_servo(), plant_suspension(), plant_zero_optimum()]
    rust = []
    for idx, (A, B, C, D, nmeas, ncon, desc, extra) in enumerate(plants, 1):
        print(f"=== plant {idx}: {desc}")
        print(f"  n = {A.shape[0]}, inputs {B.shape[1]} (ncon {ncon}), outputs {C.shape[0]} (nmeas {nmeas})")
        for k, v in extra.items():
            print(f"  {k} = {v}")
        p = parts(A, B, C, D, nmeas, ncon)
        for line in check_assumptions(p):
            print(line)
        pn, maps = normalise(p)
        pb, scale = balance(pn)
        print(f"  balancing scales: {scale}")
        # (b)
        gb, gb_lo = riccati_bisection(pb)
        if gb > 0:
            print(f"  (b) Riccati bisection: γ_opt ∈ ({gb_lo:.12e}, {gb:.12e}]")
            print(f"      at 1.000001 γ: {riccati_test(pb, gb * 1.000001)[1]}; at 0.999999 γ: {riccati_test(pb, gb * 0.999999)[1]}")
        else:
            print(f"  (b) Riccati bisection: every γ tried down to {gb_lo:.1e} is feasible (γ_opt = 0)")
            for g in (1e-2, 1e-6, 1e-12):
                ok, why, x, y = riccati_test(pb, g)
                print(f"      γ = {g:.0e}: feasible {ok}, X = {x.ravel()}, Y = {y.ravel()} ({why})")
        # same bisection without balancing, as a check of the balancing
        gb2, _ = riccati_bisection(pn)
        print(f"      without balancing: {gb2:.12e}")
        # (a)
        try:
            ga, _ = sb10ad_gamma(A, B, C, D, nmeas, ncon, max(10.0, 100 * gb))
            print(f"  (a) SB10AD job=1: γ = {ga:.12e}  (rel to (b): {ga / gb - 1 if gb > 0 else float('nan'):+.3e})")
        except Exception as e:  # noqa: BLE001
            ga = float("nan")
            print(f"  (a) SB10AD failed: {e}")
        # (c)
        try:
            gc, status, stats = lmi_gamma(pb)
            print(
                f"  (c) LMI (Clarabel): γ = {gc:.12e}, status {status}, iterations {stats.num_iters}"
                f"  (rel to (b): {gc / gb - 1 if gb > 0 else float('nan'):+.3e})"
            )
        except Exception as e:  # noqa: BLE001
            gc = float("nan")
            print(f"  (c) LMI failed: {e}")
        # Upper side.
        if gb > 0:
            target = gb * 1.0005
            ks = []
            if np.abs(pb["D11"]).max() == 0.0:
                ks.append(("own central controller (route b)", to_user(central_controller_d11_zero(pb, target), maps, scale)))
            try:
                ks.append(("SB10AD job=4", sb10ad_controller(A, B, C, D, nmeas, ncon, target)))
            except Exception as e:  # noqa: BLE001
                print(f"      SB10AD job=4 at {target:.6e} failed: {e}")
            for name, k in ks:
                cl = lft_lower(A, B, C, D, nmeas, ncon, k)
                ab = max(np.linalg.eigvals(cl[0]).real)
                sw, wpk = sweep_norm(*cl)
                try:
                    cn = control_norm(*cl)
                except Exception as e:  # noqa: BLE001
                    cn = float("nan")
                    print(f"      control.norm failed: {e}")
                print(
                    f"  upper side, {name} at γ = {target:.9e}: closed-loop abscissa {ab:.3e}, "
                    f"sweep {sw:.9e} at ω = {wpk:.4e}, control.norm {cn:.9e}, norm/γ_ref = {max(sw, cn) / gb:.6f}"
                )
        else:
            for target in (1e-2, 1e-4, 1e-6):
                ks = [("own central controller (route b)", to_user(central_controller_d11_zero(pb, target), maps, scale))]
                try:
                    ks.append(("SB10AD job=4", sb10ad_controller(A, B, C, D, nmeas, ncon, target)))
                except Exception as e:  # noqa: BLE001
                    print(f"      SB10AD job=4 at {target:.1e} failed: {e}")
                for name, k in ks:
                    cl = lft_lower(A, B, C, D, nmeas, ncon, k)
                    ab = max(np.linalg.eigvals(cl[0]).real)
                    sw, wpk = sweep_norm(*cl)
                    print(f"  γ = {target:.0e}, {name}: closed-loop abscissa {ab:.3e}, sweep norm {sw:.3e} (< γ: {sw < target})")
            print(f"  ‖P11‖∞ = {sweep_norm(p['A'], p['B1'], p['C1'], p['D11'])[0]:.6e}")
        print(flush=True)
        rust.append(rust_plant(f"plant{idx}", f"{desc}; references (a) {ga:.17e}, (b) {gb:.17e}, (c) {gc:.17e}", A, B, C, D))
    print("=== Rust")
    print("\n\n".join(rust))


if __name__ == "__main__":
    sys.exit(main())
