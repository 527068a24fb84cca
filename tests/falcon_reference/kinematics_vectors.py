#!/usr/bin/env python3
"""Reference vectors for tests/falcon_driver_test.cpp (FalconReference.*).

An independent re-statement of libnifalcon's Falcon kinematics, from its sources
(github.com/libnifalcon/libnifalcon, master):
  include/falcon/core/FalconGeometry.h    a, b, c, d, e, f, r, s (metres), the
                                           arm azimuths phy = {pi/2, -pi/6, -5pi/6}
                                           + pi/12, PI = 3.14159265 as written there
  src/kinematic/FalconKinematicStamper.cpp IK: theta3 = acos((v+f)/b), theta1 from
                                           the quadratic in tan(theta1/2), the "-"
                                           root (T1b)
  include/falcon/core/FalconKinematic.h   getTheta(): encoder count -> degrees
Forward kinematics is solved here by Newton on that IK (numerical Jacobian) to
1e-13 m, not by libnifalcon's FK (which stops at 0.01 rad of joint error).
Nothing here is taken from imp's C++ code. Run: python3 kinematics_vectors.py
"""
import math

a, b, c, d, e, f, r, s = 0.060, 0.1025, 0.01443, 0.01125, 0.01125, -0.025, 0.0400, -0.02309
PI = 3.14159265
OFFSET = PI / 12
PHY = [PI / 2 + OFFSET, -PI / 6 + OFFSET, -5 * PI / 6 + OFFSET]


def ik(p):
    out = []
    for phi in PHY:
        cp, sp = math.cos(phi), math.sin(phi)
        u = cp * p[0] + sp * p[1] - r  # P = R(phi) * p + (-r, -s, 0)
        v = -sp * p[0] + cp * p[1] - s
        w = p[2]
        t3 = math.acos((v + f) / b)
        st = math.sin(t3)
        common = (w * w + u * u + 2 * c * u + a * a + c * c - d * d - e * e - b * b * st * st
                  - 2 * b * e * st - 2 * b * d * st - 2 * d * e)
        l0 = common - 2 * a * u - 2 * a * c
        l1 = -4 * a * w
        l2 = common + 2 * a * u + 2 * a * c
        t = (-l1 - math.sqrt(l1 * l1 - 4 * l0 * l2)) / (2 * l2)
        out.append(2 * math.atan(t))
    return out


def encoder_degrees(count):
    return ((0.01425 * PI / (320 * 4)) * count) / ((PI * 0.110) / 360.0) + 35


def solve3(m, y):
    m = [row[:] + [y[i]] for i, row in enumerate(m)]
    for k in range(3):
        piv = max(range(k, 3), key=lambda i: abs(m[i][k]))
        m[k], m[piv] = m[piv], m[k]
        for i in range(k + 1, 3):
            q = m[i][k] / m[k][k]
            for j in range(k, 4):
                m[i][j] -= q * m[k][j]
    x = [0.0] * 3
    for i in (2, 1, 0):
        x[i] = (m[i][3] - sum(m[i][j] * x[j] for j in range(i + 1, 3))) / m[i][i]
    return x


def fk(theta, guess=(0.0, 0.0, 0.12)):
    p = list(guess)
    for _ in range(100):
        g = [t - want for t, want in zip(ik(p), theta)]
        h = 1e-7
        jac = [[0.0] * 3 for _ in range(3)]
        for j in range(3):
            q = list(p)
            q[j] += h
            gj = ik(q)
            for i in range(3):
                jac[i][j] = (gj[i] - theta[i] - g[i]) / h
        step = solve3(jac, g)
        p = [p[i] - step[i] for i in range(3)]
        if max(abs(x) for x in step) < 1e-13:
            break
    return p


def main():
    print("// {theta0, theta1, theta2 (rad)}, {x, y, z (m)}: libnifalcon's IK at grid positions")
    for x in (-0.04, 0.0, 0.04):
        for y in (-0.04, 0.0, 0.04):
            for z in (0.09, 0.13, 0.17):
                try:
                    t = ik((x, y, z))
                except ValueError:
                    continue  # out of reach: acos or sqrt domain
                print("    {{%.12f, %.12f, %.12f}, {%.6f, %.6f, %.6f}}," % (t[0], t[1], t[2], x, y, z))
    print("// {encoder counts}, {x, y, z (m)}: getTheta() then FK (Newton on libnifalcon's IK)")
    for enc in ((0, 0, 0), (500, -300, 200), (-800, 400, 1200), (1000, 1000, 1000),
                (-1000, -1000, -1000), (1100, -600, 0), (-400, 900, -700)):
        t = [math.radians(encoder_degrees(n)) for n in enc]
        p = fk(t)
        assert max(abs(u - v) for u, v in zip(ik(p), t)) < 1e-10
        print("    {{%d, %d, %d}, {%.9f, %.9f, %.9f}}," % (enc + tuple(p)))


if __name__ == "__main__":
    main()
