"""Symbolic derivation of the shank equation of motion (sympy).

Planar two-link chain, X forward, Y up, gravity -g Y.  The hip H moves with
prescribed acceleration, the thigh angle theta_t(t) is prescribed, the shank
angle theta_s is the single degree of freedom.  Angles are measured from the
downward vertical, counter-clockwise positive.

The equation is derived twice and the two results are checked to agree:
  1. Lagrange: L = T - V of the shank with the knee moving as prescribed,
     generalised forces of the damper (virtual work of the force on pin P2)
     and of the extension stop (virtual work F r d(theta_k)).
  2. Newton-Euler: linear and angular momentum balance of the shank about
     its centre of mass, with the unknown knee reaction eliminated.

Run directly to print the result:  python derive_eom.py
"""

import sympy as sp

t = sp.symbols("t", real=True)
m2, I2, a2, l1, g, s, b, r = sp.symbols("m2 I2 a2 l1 g s b r", positive=True)
T, F = sp.symbols("T F", real=True)  # damper tension (+ pulls pins together), stop force (>= 0)

# Plain symbols used to state the final result.
th_s, om_s, th_t, om_t, al_t, ax, ay = sp.symbols(
    "theta_s omega_s theta_t omega_t alpha_t a_x a_y", real=True)


def _vec(x, y):
    return sp.Matrix([x, y, 0])


def _cross_z(u, v):
    return u[0] * v[1] - u[1] * v[0]


def derive():
    """Return a dict with the derived expressions (see keys below)."""
    qs = sp.Function("theta_s", real=True)(t)
    qt = sp.Function("theta_t", real=True)(t)
    xh = sp.Function("x_h", real=True)(t)
    yh = sp.Function("y_h", real=True)(t)

    H = _vec(xh, yh)
    K = H + l1 * _vec(sp.sin(qt), -sp.cos(qt))
    G = K + a2 * _vec(sp.sin(qs), -sp.cos(qs))
    P1 = K + s * _vec(-sp.cos(qt), -sp.sin(qt))
    P2 = K + b * _vec(sp.sin(qs), -sp.cos(qs))
    d = P1 - P2
    x_len = sp.sqrt(sp.simplify(d.dot(d)))
    F2 = T * d / x_len                       # damper force on the shank pin P2
    qk = qt - qs                             # knee flexion

    # Replace derivatives by plain symbols (order matters: 2nd before 1st).
    subs = [
        (qs.diff(t, 2), sp.Symbol("alpha_s")), (qt.diff(t, 2), al_t),
        (xh.diff(t, 2), ax), (yh.diff(t, 2), ay),
        (qs.diff(t), om_s), (qt.diff(t), om_t),
        (qs, th_s), (qt, th_t),
    ]
    al_s = sp.Symbol("alpha_s")

    def plain(e):
        for a_, b_ in subs:
            e = e.subs(a_, b_)
        return e

    # ---- 1. Lagrange -----------------------------------------------------
    vG = G.diff(t)
    KE = sp.Rational(1, 2) * m2 * vG.dot(vG) + sp.Rational(1, 2) * I2 * qs.diff(t) ** 2
    V = m2 * g * G[1]
    L = KE - V
    Q_T = F2.dot(P2.diff(qs))                # virtual work of damper force on P2
    Q_stop = F * r * qk.diff(qs)             # dW = F r d(theta_k), d(theta_k)/d(theta_s) = -1
    lag = L.diff(qs.diff(t)).diff(t) - L.diff(qs) - Q_T - Q_stop
    acc_lagrange = sp.solve(sp.Eq(plain(lag), 0), al_s)[0]

    # ---- 2. Newton-Euler -------------------------------------------------
    aG = G.diff(t, 2)
    grav = _vec(0, -m2 * g)
    R = m2 * aG - grav - F2                  # knee reaction on the shank at K
    tau_stop = -F * r                        # torque on shank, flexes the knee (theta_k up = theta_s down)
    ne = I2 * qs.diff(t, 2) - (_cross_z(K - G, R) + _cross_z(P2 - G, F2) + tau_stop)
    acc_newton = sp.solve(sp.Eq(plain(ne), 0), al_s)[0]

    agree = sp.simplify(sp.expand_trig(acc_lagrange - acc_newton)) == 0

    # ---- compact closed form, checked against both -----------------------
    I_K = I2 + m2 * a2 ** 2
    thk = th_t - th_s
    x_closed = sp.sqrt(s ** 2 + b ** 2 - 2 * s * b * sp.sin(thk))
    acc_closed = (-m2 * a2 * ((g + ay) * sp.sin(th_s) + ax * sp.cos(th_s)
                              + l1 * (al_t * sp.cos(thk) - om_t ** 2 * sp.sin(thk)))
                  - T * s * b * sp.cos(thk) / x_closed - F * r) / I_K
    closed_ok = sp.simplify(sp.expand_trig(acc_lagrange - acc_closed)) == 0
    x_ok = sp.simplify(sp.expand_trig(plain(x_len) ** 2 - x_closed ** 2)) == 0
    # generalised damper force equals -T dx/dtheta_s
    qT_ok = sp.simplify(plain(Q_T) + T * x_closed.diff(th_s)) == 0

    args = (th_s, om_s, th_t, om_t, al_t, ax, ay, T, F, m2, I2, a2, l1, g, s, b, r)
    return {
        "acc_lagrange": acc_lagrange,
        "acc_newton": acc_newton,
        "acc_closed": acc_closed,
        "x_closed": x_closed,
        "lagrange_equals_newton": agree,
        "closed_form_equals_lagrange": closed_ok,
        "damper_length_formula_ok": x_ok,
        "damper_generalised_force_ok": qT_ok,
        "args": args,
        "acc_lagrange_func": sp.lambdify(args, acc_lagrange, "numpy"),
        "acc_newton_func": sp.lambdify(args, acc_newton, "numpy"),
    }


if __name__ == "__main__":
    res = derive()
    for k in ("lagrange_equals_newton", "closed_form_equals_lagrange",
              "damper_length_formula_ok", "damper_generalised_force_ok"):
        print(f"{k}: {res[k]}")
    print("theta_s'' =", sp.latex(res["acc_closed"]))
