#!/usr/bin/env python3
"""Writes config/vehicles/ssn.toml, the corrected generic SSN, from the faithful import of
Appendix B (config/vehicles/ssn-appendix-b.toml) and the appendix text (for the raw Roddy
station numbers). Every changed value says why in its source; everything else is Appendix B.

    tools/import/make_ssn_corrected.py tests/dynamics/data/SSNmodel.H \
        config/vehicles/ssn-appendix-b.toml > config/vehicles/ssn.toml
"""
import re
import sys

h_text, b_path = sys.argv[1], sys.argv[2]
H = open(h_text).read()
stations = [float(s) for s in re.findall(r"STATION_TO_BODY\(([0-9.]+)\)", H)]
bbx = [float(s) for s in re.findall(r"B_BX_TO_FEET\(([0-9.]+)\)", H)]
n = len(stations)
assert n == 25 and len(bbx) == 50 and bbx[:25] == bbx[25:], (n, len(bbx))
bbx = bbx[:25]

L_FT, H_FT = 360.0, 32.0
xx = [(s - 20.4167 / 2.0) * L_FT / 20.4167 for s in stations]
hh = [y * H_FT for y in bbx]

def arr(v):
    return "[" + ", ".join(repr(x) for x in v) + "]"

out = []
for line in open(b_path).read().splitlines():
    key = line.split(" = ", 1)[0]
    if key == "name":
        line = 'name = "Generic SSN (Appendix B, corrected)"'
    elif key == "origin":
        line = ('origin = "Thesis Appendix B (SSNmodel.H), British-units branch, with the corrections '
                'listed in docs/ssn-appendix-b-comparison.md"')
    elif key == "xx":
        line = ('xx = { unit = "ft", source = "Keel correction: Appendix B reuses SUBOFF\'s 14.2917 ft station '
                'table unscaled; Roddy\'s stations (Appendix B line 402) rescaled to L = 360 ft: '
                '(x - 20.4167/2) * 360 / 20.4167", value = ' + arr(xx) + " }")
    elif key in ("hh", "bb"):
        line = (key + ' = { unit = "ft", source = "Keel correction: Appendix B uses SUBOFF\'s B_BX_TO_FEET(y) = '
                'y * 1.16667 ft; Roddy\'s B/B_x values scaled to the SSN hull H = 32 ft: y * 32", value = '
                + arr(hh) + " }")
    elif key == "M_uu_delta_stern":
        line = ('M_uu_delta_stern = { value = -0.002392481, unit = "1", source = "Keel correction of Appendix B '
                'line 311 (- x_rs * Z_uu_delta_s / 2.0 = -0.4306 with x_rs in ft): the arm as a fraction of L '
                '(x_rs / L = -0.427), since rho/2 L^3 already supplies L (reference 2.10.3), and without the '
                'extra / 2.0 (Z_uu_delta_s is already halved; the moment of a force is arm x force, as in '
                'Phoenix M_uu_delta_stern = 0.377 L Z_uu_delta_s): -(-0.427) * -0.005603" }')
    elif key == "N_uu_delta_rs":
        line = ('N_uu_delta_rs = { value = 0.0025193, unit = "1", source = "Keel correction of Appendix B '
                'line 355 (- x_rs * Y_uu_delta_rs / 2.0 = 0.4535 with x_rs in ft): x_rs / L = -0.427 and no '
                'extra / 2.0, as for M_uu_delta_stern: -(-0.427) * 0.0059" }')
    elif key == "Z_uu_delta_b":
        line = ('Z_uu_delta_b = { value = -0.0028015, unit = "1", source = "Keel estimate (Appendix B has 0: '
                'no bow planes): fairwater (sail) planes at half the stern planes\' Z_uu_delta_s = -0.005603" }')
    elif key == "M_uu_delta_bow":
        line = ('M_uu_delta_bow = { value = 0.00084045, unit = "1", source = "Keel estimate (Appendix B has 0): '
                'fairwater planes 0.30 L forward of the origin, arm x force as for M_uu_delta_stern: '
                '-(0.30) * -0.0028015" }')
    elif key == "M_uw":
        line = ('M_uw = { value = 0.010324, unit = "1", source = "Keel correction of Appendix B line 303 '
                '(M_uw = -0.010324): the Munk moment of a body of revolution has M_w = -N_v (here N_uv = '
                '-0.013648), and Roddy lists M_w = +0.010324 for SUBOFF; with the printed sign the stern planes '
                'reverse at every speed (docs/ssn-appendix-b-comparison.md)" }')
    elif key == "X_uu_delta_b_delta_b":
        line = ('X_uu_delta_b_delta_b = { value = -0.002545, unit = "1", source = "Keel estimate (Appendix B has 0): '
                'half the stern planes\' drag X_uu_delta_s_delta_s = -1.018E-2/2.0, as the planes are half as large" }')
    elif key == "X_vr":
        line = ('X_vr = { value = 0.016186, unit = "1", source = "Keel estimate (Appendix B has 0, as SUBOFF\'s '
                'Appendix A): the ideal-fluid (Munk) surge force of the sway added mass, X = -Y_v_dot v r (the '
                'surge row of -C_A(nu) nu for a body of revolution, Fossen 2011 eq. 6.43): -Y_v_dot = 0.016186 of '
                'this same set. The set already carries the matching sway and yaw terms (Y_ur, N_uv); without '
                'this one a turning boat feels the centripetal coupling of its own mass only and barely slows" }')
    elif key == "X_rr":
        line = ('X_rr = { value = 0.000398, unit = "1", source = "Keel estimate (Appendix B has 0): the Munk surge '
                'force of the sway-yaw added mass, X = -Y_r_dot r^2 (Fossen 2011 eq. 6.43): -Y_r_dot = 0.000398" }')
    elif key == "X_wq":
        line = ('X_wq = { value = -0.014529, unit = "1", source = "Keel estimate (Appendix B has 0): the Munk surge '
                'force of the heave added mass, X = Z_w_dot w q (Fossen 2011 eq. 6.43): Z_w_dot = -0.014529" }')
    elif key == "X_qq":
        line = ('X_qq = { value = -0.000633, unit = "1", source = "Keel estimate (Appendix B has 0): the Munk surge '
                'force of the heave-pitch added mass, X = Z_q_dot q^2 (Fossen 2011 eq. 6.43): Z_q_dot = -0.000633" }')
    elif key == "C_d0":
        line = ('C_d0 = { value = 0.00065, unit = "1", source = "Keel estimate (Appendix B line 181 has 0.00778, '
                'the 7 ft Phoenix AUV\'s value copied unchanged): resistance R = rho/2 L^2 C_d0 U^2 of a Los '
                'Angeles class boat from public figures, about 35000 shp (26 MW) for about 33 kn (17 m/s) '
                'submerged, propulsive efficiency ~0.75: R = 0.75 x 26e6 / 17 = 1.15e6 N, and C_d0 = R / '
                '(512 kg/m^3 x (109.7 m)^2 x (17 m/s)^2) = 0.00065 (a wetted-surface C_T of 0.003 on 2500 m^2 '
                'gives the same). Thrust scales with C_d0 too, so the steady speed is still speed_per_rpm x rpm; '
                'the boat now takes minutes, not seconds, to gain or lose speed, and slows in a turn as a '
                'submarine does (docs/trials/ssn.md)" }')
    out.append(line)
print("# Generated by tools/import/make_ssn_corrected.py: the generic SSN of Appendix B with the")
print("# corrections of docs/ssn-appendix-b-comparison.md. Keel's default vehicle.")
print("\n".join(out))
