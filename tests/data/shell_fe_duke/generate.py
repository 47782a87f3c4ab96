#!/usr/bin/env python3
"""Independent CalculiX shell-FE reference for the foldwing "duke" wing.

Writes every CalculiX input deck from the parameter block below, runs ccx
(CalculiX CrunchiX 2.20, one job at a time, OMP_NUM_THREADS=1), parses the
eigenvalue table of each .dat file and writes reference.json.

    apt-get install -y calculix-ccx     # ccx 2.20 (Debian 12)
    python3 generate.py                 # everything (verification + duke)
    python3 generate.py --only leissa   # one group: leissa, hinge, spring, duke, s4, pad005
    python3 generate.py --write-only    # decks only, no ccx runs

Only the Python standard library and numpy are used. See README.md for the
model (how the "pad" hinge model is realised in CalculiX) and the results.
"""
import argparse
import datetime
import json
import math
import os
import re
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

# --------------------------------------------------------------------------
# Parameter block. Every duke value is copied from
# crates/fw-core/src/case/duke.toml (foldwing repository); placement rules
# from crates/fw-core/src/geometry.rs.
# --------------------------------------------------------------------------
MATERIALS = {
    # duke.toml [materials.lucite]
    "lucite": {"E": 3.1e9, "nu": 0.35, "rho": 1190.0},
    # duke.toml [materials.aluminium]
    "aluminium": {"E": 69.0e9, "nu": 0.33, "rho": 2700.0},
}
DUKE = [
    # duke.toml [[components]] name = "A": clamped along its root chord
    {"name": "A", "material": "lucite", "thickness": 2.38e-3,
     "root_chord": 0.3048, "tip_chord": 0.24384, "span": 0.0762,
     "le_sweep": 38.66, "support": "clamped"},
    # duke.toml [[components]] name = "B"; hinge A-B
    {"name": "B", "material": "aluminium", "thickness": 2.54e-4,
     "root_chord": 0.24384, "tip_chord": 0.1016, "span": 0.1778,
     "le_sweep": 38.66, "fold_angle": 30.0,
     "hinge": {"stiffness": 0.18,
               "points": [0.0081, 0.065, 0.122, 0.178, 0.236]}},
    # duke.toml [[components]] name = "C"; hinge B-C
    {"name": "C", "material": "aluminium", "thickness": 2.54e-4,
     "root_chord": 0.1016, "tip_chord": 0.04064, "span": 0.1524,
     "le_sweep": 21.80, "fold_angle": 0.0,
     "hinge": {"stiffness": 0.18, "points": [0.010, 0.058, 0.0914]}},
]
PAD_WIDTH = 0.01          # [m] pad_width default of the converged formulation (issue 13)
PAD_WIDTH_ALT = 0.005     # [m] colleague's cross-check
# (theta_B, theta_C) [deg], absolute dihedrals from the fuselage plane (geometry.rs)
DUKE_CONFIGS = [(30.0, 0.0), (30.0, 30.0), (30.0, 60.0), (0.0, 0.0)]
# target element sizes [m] of the mesh sequence (chordwise outside pads and spanwise)
DUKE_MESHES = [0.010, 0.005, 0.0025]
N_MODES = 10

# Leissa square cantilever (C-F-F-F), nu = 0.3; plate of the project test
# tests/tests/leissa_square_cantilever.rs: a = 1 m, h = 0.01 m, E = 210 GPa,
# rho = 7800 kg/m^3.  Published lambda^2 = w a^2 sqrt(rho h / D):
# A. W. Leissa, "The free vibration of rectangular plates", J. Sound Vib.
# 31(3), 257-293 (1973), square C-F-F-F (same as code_aster SDLS01) -- the
# source the project test cites; and the values quoted in the issue brief
# (Leissa, Vibration of Plates, NASA SP-160, 1969).
LEISSA_1973 = [3.492, 8.525, 21.43, 27.33, 31.11]
LEISSA_BRIEF = [3.492, 8.547, 21.44, 27.46, 31.17]
LEISSA_PLATE = {"a": 1.0, "h": 0.01, "E": 210e9, "nu": 0.3, "rho": 7800.0}
LEISSA_MESHES = [8, 16, 32, 64]

CCX = os.environ.get("CCX", "ccx")

# Knot-generating dummy beams along the pad edges (see README): square
# section b x b, E and rho chosen so that their stiffness and mass are
# negligible (the effect is measured in the verification, "knot_effect").
DUMMY_BEAM = {"b": 1.0e-4, "E": 1.0e6, "rho": 1.0e-6}

# --------------------------------------------------------------------------
# Geometry (geometry.rs): component k is placed at o_k with rotation R_x(th_k)
#   x = o_k + R_x(th_k) (zeta, eta, 0),
#   o_k = o_{k-1} + R_x(th_{k-1}) (l tan L, l, 0)_{k-1}
# --------------------------------------------------------------------------


def rot_x(theta_deg):
    t = math.radians(theta_deg)
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def edge_segments(chord, intervals, h, n_pad):
    """Corner positions s along an edge of length `chord`: pad intervals get
    n_pad elements each, the gaps ceil(len/h). Returns (segments, counts)."""
    brk = [0.0, chord]
    for a, b in intervals:
        brk += [a, b]
    brk = sorted(set(round(x, 12) for x in brk))
    segs = []
    for a, b in zip(brk[:-1], brk[1:]):
        if b - a < 1e-9:
            continue
        pad = any(abs(a - p0) < 1e-9 and abs(b - p1) < 1e-9 for p0, p1 in intervals)
        segs.append([a, b, pad])
    counts = [n_pad if pad else max(1, math.ceil((b - a) / h - 1e-9))
              for a, b, pad in segs]
    return segs, counts


def corners_from(segs, counts):
    s = [0.0]
    for (a, b, _), n in zip(segs, counts):
        s += list(np.linspace(a, b, n + 1)[1:])
    return np.array(s)


class Model:
    """Shell model: plates, hinges (pads + averaged-rotation springs)."""

    def __init__(self, etype="S8R"):
        self.etype = etype
        self.nodes = []          # (id, x, y, z)
        self.plates = []
        self.next_node = 1
        self.next_elem = 1
        self.aux = []            # auxiliary (scalar) nodes
        self.springs = []        # (elem, n1, n2, K)
        self.equations = []      # list of [(node, dof, coef), ...]
        self.boundary = []       # (node, dof1, dof2)
        self.tied = set()
        self.dummy_beams = []    # (elem, n1, n2): knot generators (see add_hinge)
        self.dummy_set = set()
        self.notes = []

    def add_node(self, xyz):
        n = self.next_node
        self.next_node += 1
        self.nodes.append((n, float(xyz[0]), float(xyz[1]), float(xyz[2])))
        return n

    def add_plate(self, name, mat, thick, origin, rot, root_chord, tip_chord,
                  span, le_sweep_deg, u_in, u_out, nv, clamped=False):
        """Mapped mesh of a trapezoid: zeta = eta tan(L) + u c(eta); the
        chordwise parameter u of node line i blends linearly from u_in[i]
        (eta = 0) to u_out[i] (eta = span)."""
        q = self.etype == "S8R"
        nu_e = len(u_in) - 1
        assert len(u_out) == nu_e + 1
        ni = 2 * nu_e + 1 if q else nu_e + 1
        nj = 2 * nv + 1 if q else nv + 1

        def uline(i):  # u at inboard/outboard for fine index i
            if q:
                if i % 2 == 0:
                    return u_in[i // 2], u_out[i // 2]
                k = i // 2
                return 0.5 * (u_in[k] + u_in[k + 1]), 0.5 * (u_out[k] + u_out[k + 1])
            return u_in[i], u_out[i]

        tanl = math.tan(math.radians(le_sweep_deg))
        grid = {}
        for j in range(nj):
            v = j / (nj - 1)
            eta = v * span
            c = root_chord + (tip_chord - root_chord) * v
            for i in range(ni):
                if q and i % 2 == 1 and j % 2 == 1:
                    continue
                a, b = uline(i)
                u = (1 - v) * a + v * b
                zeta = eta * tanl + u * c
                grid[(i, j)] = self.add_node(origin + rot @ np.array([zeta, eta, 0.0]))
        elems = []
        step = 2 if q else 1
        for j in range(0, nj - 1, step):
            for i in range(0, ni - 1, step):
                if q:
                    con = [grid[(i, j)], grid[(i + 2, j)], grid[(i + 2, j + 2)], grid[(i, j + 2)],
                           grid[(i + 1, j)], grid[(i + 2, j + 1)], grid[(i + 1, j + 2)], grid[(i, j + 1)]]
                else:
                    con = [grid[(i, j)], grid[(i + 1, j)], grid[(i + 1, j + 1)], grid[(i, j + 1)]]
                elems.append((self.next_elem, con))
                self.next_elem += 1

        def edge(jrow, chord_edge):
            out = []
            for i in range(ni):
                a, b = uline(i)
                u = a if jrow == 0 else b
                out.append((u * chord_edge, grid[(i, jrow)]))
            return out
        p = {"name": name, "mat": mat, "thick": thick, "elems": elems,
             "inboard": edge(0, root_chord), "outboard": edge(nj - 1, tip_chord),
             "n_nodes": len(grid)}
        self.plates.append(p)
        if clamped:
            for _, n in p["inboard"]:
                self.boundary.append((n, 1, 6))
        return p

    def add_hinge(self, pin, pout, intervals, K, knots=True):
        """Pad model: over each pad [s0, s1] the three translations of the
        coincident edge nodes are tied; a spring K acts on the pad-averaged
        rotations about x, phi_bar = (1/w) int_pad phi ds, each realised as
        dof 1 of an auxiliary node through a linear *EQUATION."""
        ein, eout = pin["outboard"], pout["inboard"]
        assert len(ein) == len(eout)
        for (s1, n1), (s2, n2) in zip(ein, eout):
            assert abs(s1 - s2) < 1e-9, (s1, s2)
        svals = np.array([s for s, _ in ein])
        q = self.etype == "S8R"
        for s0, s1 in intervals:
            idx = [k for k, s in enumerate(svals) if s0 - 1e-9 <= s <= s1 + 1e-9]
            assert abs(svals[idx[0]] - s0) < 1e-9 and abs(svals[idx[-1]] - s1) < 1e-9, \
                ("pad ends must be mesh nodes", s0, s1, svals[idx[0]], svals[idx[-1]])
            w = s1 - s0
            wts = {k: 0.0 for k in idx}
            step = 2 if q else 1
            for a in range(idx[0], idx[-1], step):
                L = svals[a + step] - svals[a]
                if q:
                    wts[a] += L / 6
                    wts[a + 1] += 2 * L / 3
                    wts[a + 2] += L / 6
                else:
                    wts[a] += L / 2
                    wts[a + 1] += L / 2
            # translations: outboard-plate node = inboard-plate node
            for k in idx:
                if eout[k][1] in self.tied:
                    continue  # node shared by two adjacent pads
                self.tied.add(eout[k][1])
                for d in (1, 2, 3):
                    self.equations.append([(eout[k][1], d, 1.0), (ein[k][1], d, -1.0)])
            # knot generators: the rotation about x of a shell node exists in
            # ccx only at a knot (a node with more than one expansion), so a
            # near-massless, near-zero-stiffness B31 beam chain is laid along
            # each pad edge (every pad node then belongs to a shell and a beam)
            if not knots:
                continue  # translations only (used to measure the knot artefact)
            for edge_nodes in (ein, eout):
                for a in range(idx[0], idx[-1]):
                    pair = (edge_nodes[a][1], edge_nodes[a + 1][1])
                    if pair not in self.dummy_set:
                        self.dummy_set.add(pair)
                        self.dummy_beams.append((self.next_elem, pair[0], pair[1]))
                        self.next_elem += 1
            # averaged rotations and the spring
            xyz = None
            refs = []
            for edge_nodes in (ein, eout):
                nid = self.next_node
                c = self.nodes[edge_nodes[idx[len(idx) // 2]][1] - 1]
                self.add_node(c[1:])
                self.aux.append(nid)
                eq = [(nid, 1, 1.0)] + [(edge_nodes[k][1], 4, -wts[k] / w) for k in idx]
                self.equations.append(eq)
                self.boundary.append((nid, 2, 3))
                refs.append(nid)
            self.springs.append((self.next_elem, refs[0], refs[1], K))
            self.next_elem += 1

    def write(self, path, step="frequency", nmodes=N_MODES, static_loads=None,
              title="", node_print=None, node_file=False):
        L = []
        L.append("*HEADING")
        L.append(title)
        L.append("** written by generate.py (foldwing tests/data/shell_fe_duke); do not edit")
        L.append("*NODE, NSET=NALL")
        for n, x, y, z in self.nodes:
            L.append(f"{n}, {x:.12e}, {y:.12e}, {z:.12e}")
        for p in self.plates:
            L.append(f"*ELEMENT, TYPE={self.etype}, ELSET=E{p['name']}")
            for e, con in p["elems"]:
                L.append(", ".join(str(v) for v in [e] + con))
        if self.springs:
            L.append("*ELEMENT, TYPE=SPRING2, ELSET=ESPRINGS")
            for e, a, b, _ in self.springs:
                L.append(f"{e}, {a}, {b}")
        if self.dummy_beams:
            L.append("*ELEMENT, TYPE=B31, ELSET=EKNOT")
            for e, a, b in self.dummy_beams:
                L.append(f"{e}, {a}, {b}")
        used = {}
        for p in self.plates:
            used.setdefault(p["mat"]["key"], p["mat"])
        for key, m in used.items():
            L.append(f"*MATERIAL, NAME={key.upper()}")
            L.append("*ELASTIC")
            L.append(f"{m['E']:.9e}, {m['nu']:.6f}")
            L.append("*DENSITY")
            L.append(f"{m['rho']:.9e}")
        for p in self.plates:
            L.append(f"*SHELL SECTION, ELSET=E{p['name']}, MATERIAL={p['mat']['key'].upper()}")
            L.append(f"{p['thick']:.9e}")
        if self.dummy_beams:
            d = DUMMY_BEAM
            L.append("*MATERIAL, NAME=KNOTDUMMY")
            L.append("*ELASTIC")
            L.append(f"{d['E']:.6e}, 0.3")
            L.append("*DENSITY")
            L.append(f"{d['rho']:.6e}")
            L.append("*BEAM SECTION, ELSET=EKNOT, MATERIAL=KNOTDUMMY, SECTION=RECT")
            L.append(f"{d['b']:.6e}, {d['b']:.6e}")
            L.append("0., 0., 1.")
        if self.springs:
            # all springs of a model share K; one *SPRING card per value
            ks = sorted(set(k for *_, k in self.springs))
            if len(ks) == 1:
                L.append("*SPRING, ELSET=ESPRINGS")
                L.append("1, 1")
                L.append(f"{ks[0]:.9e}")
            else:
                raise NotImplementedError("one spring constant per model")
        if self.equations:
            L.append("*EQUATION")
            for eq in self.equations:
                L.append(str(len(eq)))
                terms = [f"{n}, {d}, {c:.12e}" for n, d, c in eq]
                for k in range(0, len(terms), 4):
                    L.append(", ".join(terms[k:k + 4]))
        if self.boundary:
            L.append("*BOUNDARY")
            for n, d1, d2 in self.boundary:
                L.append(f"{n}, {d1}, {d2}")
        if self.aux:
            L.append("*NSET, NSET=NAUX")
            for k in range(0, len(self.aux), 8):
                L.append(", ".join(str(v) for v in self.aux[k:k + 8]))
        L.append("*STEP")
        if step == "frequency":
            L.append("*FREQUENCY")
            L.append(f"{nmodes}")
        else:
            L.append("*STATIC")
            L.append("*CLOAD")
            for n, d, f in static_loads:
                L.append(f"{n}, {d}, {f:.12e}")
        if node_print:
            L.append(f"*NODE PRINT, NSET={node_print}")
            L.append("U")
        if node_file:
            L.append("*NODE FILE")
            L.append("U")
        L.append("*END STEP")
        with open(path, "w") as f:
            f.write("\n".join(L) + "\n")


def material(key, scale_E=1.0):
    if isinstance(key, dict):
        m, name = dict(key), "MAT"
    else:
        m, name = dict(MATERIALS[key]), key
    m["E"] *= scale_E
    m["key"] = name if scale_E == 1.0 else f"{name}_Ex{scale_E:g}"
    return m


# --------------------------------------------------------------------------
# running ccx and parsing
# --------------------------------------------------------------------------

def run_ccx(deck_path):
    job = deck_path[:-4]
    env = dict(os.environ, OMP_NUM_THREADS="1", CCX_NPROC_STIFFNESS="1",
               CCX_NPROC_EQUATION_SOLVER="1", CCX_NPROC_RESULTS="1")
    wd = os.path.dirname(job)
    with open(job + ".log", "w") as log:
        r = subprocess.run([CCX, "-i", os.path.basename(job)], cwd=wd, env=env,
                           stdout=log, stderr=subprocess.STDOUT)
    text = open(job + ".log").read()
    if r.returncode != 0 or "*ERROR" in text:
        raise RuntimeError(f"ccx failed for {deck_path}: see {job}.log")
    # keep the deck and the .dat (parsed next); drop the bulky by-products
    for ext in (".frd", ".12d", ".cvg", ".sta", ".log"):
        if os.path.exists(job + ext):
            os.remove(job + ext)
    if os.path.exists(os.path.join(wd, "spooles.out")):
        os.remove(os.path.join(wd, "spooles.out"))
    return job


def parse_eigen(job):
    txt = open(job + ".dat").read()
    i = txt.find("E I G E N V A L U E   O U T P U T")
    out = []
    for line in txt[i:].splitlines()[1:]:
        if "P A R T I C I P" in line or "E F F E C T I V E" in line:
            break
        p = line.split()
        if len(p) == 5 and p[0].isdigit():
            out.append(float(p[3]))
    return out


def parse_node_print(job, nodes):
    txt = open(job + ".dat").read()
    res = {}
    for line in txt.splitlines():
        p = line.split()
        if len(p) == 4 and p[0].isdigit() and int(p[0]) in nodes:
            res[int(p[0])] = [float(v) for v in p[1:]]
    return res


def ccx_version():
    r = subprocess.run([CCX, "-v"], capture_output=True, text=True)
    m = re.search(r"Version\s+([0-9.]+)", r.stdout + r.stderr)
    return m.group(1) if m else "unknown"


# --------------------------------------------------------------------------
# model builders
# --------------------------------------------------------------------------

def leissa_model(n, etype="S8R", cut=None, K=None):
    """Square C-F-F-F plate, n x n elements. cut: None, or build it as two
    plates (span a/2 each) hinged along eta = a/2 with one pad per element
    edge and spring K per pad."""
    P = LEISSA_PLATE
    mat = {"E": P["E"], "nu": P["nu"], "rho": P["rho"]}
    m = Model(etype)
    u = np.linspace(0, 1, n + 1)
    M = material(mat)
    if cut is None:
        m.add_plate("P", M, P["h"], np.zeros(3), rot_x(0), P["a"], P["a"], P["a"], 0.0,
                    u, u, n, clamped=True)
    else:
        a = m.add_plate("A", M, P["h"], np.zeros(3), rot_x(0), P["a"], P["a"], P["a"] / 2,
                        0.0, u, u, n // 2, clamped=True)
        b = m.add_plate("B", M, P["h"], np.array([0.0, P["a"] / 2, 0.0]), rot_x(0), P["a"],
                        P["a"], P["a"] / 2, 0.0, u, u, n // 2)
        pads = [(u[k] * P["a"], u[k + 1] * P["a"]) for k in range(n)]
        m.add_hinge(a, b, pads, K)
    return m


def chain_model(comps, thetas, pad_width, h, etype="S8R", n_pad=None, scale_E=None,
                intervals_override=None, springs=True):
    """A chain of trapezoidal plates placed as geometry.rs does, hinged with
    the pad model. thetas: absolute fold angles [deg] of each component (A: 0)."""
    if n_pad is None:
        n_pad = max(1, int(round(pad_width / h)))
    ncomp = len(comps)
    # pad intervals per hinge k (between comps[k-1] and comps[k])
    pads = {}
    for k in range(1, ncomp):
        hp = comps[k]["hinge"]["points"]
        pads[k] = [(p - pad_width / 2, p + pad_width / 2) for p in hp]
        if intervals_override is not None:
            pads[k] = intervals_override[k]
        chord = comps[k]["root_chord"]
        for a, b in pads[k]:
            assert a >= 0 and b <= chord, ("pad off the hinge chord", comps[k]["name"], a, b)
    # chordwise corner distributions on each hinge line
    edge_u = {}
    for k in range(1, ncomp):
        chord = comps[k]["root_chord"]
        edge_u[k] = edge_segments(chord, pads[k], h, n_pad)
    # component k has inboard distribution hinge k and outboard hinge k+1;
    # a mapped mesh needs the same element count on both: refine every hinge
    # line's gaps up to the largest count
    if edge_u:
        target = max(sum(v[1]) for v in edge_u.values())
        for k, (segs, counts) in edge_u.items():
            while sum(counts) < target:
                j = max((i for i, sg in enumerate(segs) if not sg[2]),
                        key=lambda i: (segs[i][1] - segs[i][0]) / counts[i])
                counts[j] += 1
    u_in, u_out = {}, {}
    for k in range(ncomp):
        c = comps[k]
        ci, co = edge_u.get(k), edge_u.get(k + 1)
        if ci is not None:
            u_in[k] = corners_from(*ci) / c["root_chord"]
        if co is not None:
            u_out[k] = corners_from(*co) / c["tip_chord"]
        if k not in u_in:
            u_in[k] = u_out[k]
        if k not in u_out:
            u_out[k] = u_in[k]
    m = Model(etype)
    origin = np.zeros(3)
    plates = []
    prev = None
    for k, c in enumerate(comps):
        th = 0.0 if k == 0 else thetas[k]
        R = rot_x(th)
        if prev is not None:
            pc, pR, po = prev
            origin = po + pR @ np.array([pc["span"] * math.tan(math.radians(pc["le_sweep"])),
                                         pc["span"], 0.0])
        mat = material(c["material"], 1.0 if scale_E is None else scale_E[k])
        nv = max(2, math.ceil(c["span"] / h - 1e-9))
        p = m.add_plate(c["name"], mat, c["thickness"], origin, R, c["root_chord"],
                        c["tip_chord"], c["span"], c["le_sweep"], u_in[k], u_out[k], nv,
                        clamped=(c.get("support") == "clamped"))
        plates.append(p)
        prev = (c, R, origin.copy())
    Ks = set()
    for k in range(1, ncomp):
        K = comps[k]["hinge"]["stiffness"]
        Ks.add(K)
        m.add_hinge(plates[k - 1], plates[k], pads[k], K, knots=springs)
    return m, plates


# --------------------------------------------------------------------------
# studies
# --------------------------------------------------------------------------

def ensure(d):
    os.makedirs(d, exist_ok=True)
    return d


def run_model(m, name, sub, write_only=False, **kw):
    d = ensure(os.path.join(HERE, sub))
    deck = os.path.join(d, name + ".inp")
    m.write(deck, **kw)
    if write_only:
        return None
    return run_ccx(deck)


def lam(f_hz):
    P = LEISSA_PLATE
    D = P["E"] * P["h"] ** 3 / (12 * (1 - P["nu"] ** 2))
    return 2 * math.pi * f_hz * P["a"] ** 2 * math.sqrt(P["rho"] * P["h"] / D)


def ritz_cfff(deg=24, nu=0.3, ng=60):
    """Independent Kirchhoff reference for the square C-F-F-F plate: Ritz with
    w = eta^2 P_i(zeta) P_j(eta) (shifted Legendre, degree <= deg each way),
    clamped at eta = 0, exact Gauss quadrature. Returns lambda^2 of modes 1-6.
    An upper bound converging from above (numpy only)."""
    from numpy.polynomial import legendre as Lg
    t, wq = Lg.leggauss(ng)
    t = 0.5 * (t + 1)
    wq = 0.5 * wq

    def basis(n):
        V, D1, D2 = (np.zeros((n + 1, len(t))) for _ in range(3))
        for k in range(n + 1):
            c = np.zeros(k + 1)
            c[k] = 1
            V[k] = Lg.legval(2 * t - 1, c)
            D1[k] = 2 * Lg.legval(2 * t - 1, Lg.legder(c))
            D2[k] = 4 * Lg.legval(2 * t - 1, Lg.legder(c, 2))
        return V, D1, D2
    X, X1, X2 = basis(deg)
    P, P1, P2 = basis(deg)
    Y, Y1, Y2 = t ** 2 * P, 2 * t * P + t ** 2 * P1, 2 * P + 4 * t * P1 + t ** 2 * P2

    def I(A, B):
        return (A * wq) @ B.T
    K = (np.kron(I(X2, X2), I(Y, Y)) + np.kron(I(X, X), I(Y2, Y2))
         + nu * (np.kron(I(X2, X), I(Y, Y2)) + np.kron(I(X, X2), I(Y2, Y)))
         + 2 * (1 - nu) * np.kron(I(X1, X1), I(Y1, Y1)))
    M = np.kron(I(X, X), I(Y, Y))
    Li = np.linalg.inv(np.linalg.cholesky(M))
    A = Li @ K @ Li.T
    return [float(v) for v in np.sqrt(np.linalg.eigvalsh(0.5 * (A + A.T))[:6])]


def study_leissa(res, wo):
    out = {"source": "A. W. Leissa, J. Sound Vib. 31(3) 257-293 (1973), square C-F-F-F, nu=0.3 "
                     "(as cited by tests/tests/leissa_square_cantilever.rs); brief's values "
                     "(Leissa NASA SP-160 1969) listed too",
           "published_1973": LEISSA_1973, "published_brief": LEISSA_BRIEF,
           "plate": LEISSA_PLATE, "meshes": {}}
    rz = {d: ritz_cfff(d) for d in (16, 20, 24)}
    out["ritz_kirchhoff"] = {"description": "independent Ritz (generate.py ritz_cfff), "
                                            "Legendre basis degree d per direction",
                             "lambda2_by_degree": {str(d): v for d, v in rz.items()}}
    ref = rz[24]
    for et in ("S8R", "S4"):
        for n in LEISSA_MESHES:
            m = leissa_model(n, et)
            job = run_model(m, f"leissa_{et}_{n}x{n}", "verify", wo, nmodes=8)
            if job is None:
                continue
            f = parse_eigen(job)
            l2 = [lam(x) for x in f]
            out["meshes"][f"{et} {n}x{n}"] = {
                "element": et, "mesh": [n, n], "frequencies_hz": f, "lambda2": l2,
                "err_vs_1973_percent": [100 * (l2[i] / LEISSA_1973[i] - 1) for i in range(5)],
                "err_vs_brief_percent": [100 * (l2[i] / LEISSA_BRIEF[i] - 1) for i in range(5)],
                "err_vs_ritz_percent": [100 * (l2[i] / ref[i] - 1) for i in range(6)]}
            print(et, n, ["%.4f" % v for v in l2[:6]], flush=True)
    res["leissa_square_cantilever"] = out


def study_hinge(res, wo):
    """Continuous plate vs the same plate cut at eta = a/2, a pad on every
    element edge of the cut (pads cover the whole line), K large. Also the
    continuous plate with knot-generating dummy beams along the same line
    (no cut): the knot artefact alone."""
    out = {"description": "Leissa square plate (C-F-F-F) continuous vs cut in two along "
                          "eta = a/2 (parallel to the hinge axis x) with one pad per element "
                          "edge covering the whole line: translations tied, spring K on each "
                          "pad-averaged rotation; 'knots only' = continuous plate with the "
                          "knot-generating dummy beams along eta = a/2", "cases": {}}
    for n in (16, 32):
        m = leissa_model(n)
        job = run_model(m, f"hinge_continuous_{n}", "verify", wo, nmodes=8)
        fc = parse_eigen(job) if job else None
        out["cases"][f"continuous {n}x{n}"] = {"mesh": [n, n], "frequencies_hz": fc}
        # knots only
        m = leissa_model(n)
        line = sorted((nid for nid, x, y, z in m.nodes if abs(y - 0.5) < 1e-9),
                      key=lambda k: m.nodes[k - 1][1])
        for a_, b_ in zip(line[:-1], line[1:]):
            m.dummy_beams.append((m.next_elem, a_, b_))
            m.next_elem += 1
        job = run_model(m, f"hinge_knots_only_{n}", "verify", wo, nmodes=8)
        if job:
            f = parse_eigen(job)
            out["cases"][f"knots only {n}x{n}"] = {
                "mesh": [n, n], "frequencies_hz": f,
                "diff_vs_continuous_percent": [100 * (x / y - 1) for x, y in zip(f, fc)]}
            print("knots only", n, ["%.3f%%" % (100 * (x / y - 1)) for x, y in zip(f, fc)],
                  flush=True)
        for K in ((1e4, 1e6, 1e8) if n == 16 else (1e8,)):
            m = leissa_model(n, cut=True, K=K)
            job = run_model(m, f"hinge_cut_{n}_K{K:.0e}", "verify", wo, nmodes=8)
            if not job:
                continue
            f = parse_eigen(job)
            out["cases"][f"cut {n}x{n} K={K:.0e}"] = {
                "mesh": [n, n], "K_per_pad": K, "frequencies_hz": f,
                "diff_vs_continuous_percent": [100 * (x / y - 1) for x, y in zip(f, fc)]}
            print("cut", n, K, ["%.3f%%" % (100 * (x / y - 1)) for x, y in zip(f, fc)], flush=True)
    res["continuous_vs_hinged"] = out


def spring_test_components(stiff_scale):
    """Two flat rectangles (A clamped, B hinged with duke's 5 A-B pads)."""
    A = {"name": "A", "material": "aluminium", "thickness": 0.02, "root_chord": 0.24384,
         "tip_chord": 0.24384, "span": 0.0762, "le_sweep": 0.0, "support": "clamped"}
    B = {"name": "B", "material": "aluminium", "thickness": 0.005, "root_chord": 0.24384,
         "tip_chord": 0.24384, "span": 0.1778, "le_sweep": 0.0,
         "hinge": {"stiffness": 0.18, "points": DUKE[1]["hinge"]["points"]}}
    return [A, B], [stiff_scale, stiff_scale]


def study_spring(res, wo):
    """Rigid-plate checks of the spring on the pad-averaged rotation."""
    # E x 1 on purpose: with E x 1000 the eigenvalue of the 1.9 Hz hinge mode
    # loses ~0.3 % to round-off (stiffness ratio ~1e11; checked on a pure-ccx
    # pendulum without any MPC, README); plate modes of B are > 100x higher
    comps, scale = spring_test_components(1.0)
    B = comps[1]
    mat = MATERIALS["aluminium"]
    K = B["hinge"]["stiffness"]
    N = len(B["hinge"]["points"])
    c, l, h = B["root_chord"], B["span"], B["thickness"]
    Ix = mat["rho"] * h * c * (l ** 3 / 3 + l * h ** 2 / 12)
    f_exact = math.sqrt(N * K / Ix) / (2 * math.pi)
    out = {"description": "Plates A (clamped, 20 mm) and B (5 mm), aluminium (E x 1: "
                          "B's first plate mode is ~100 x f_hinge), B on the 5 duke A-B pads (w = 0.01 m), K = 0.18 N m/rad "
                          "per pad. Frequency: f = sqrt(N K / I_x)/(2 pi), "
                          "I_x = rho h c (l^3/3 + l h^2/12). Static: tip line load, "
                          "rotation = M / (N K).",
           "f_exact_hz": f_exact, "cases": {}}
    for hmesh in (0.01, 0.005):
        m, plates = chain_model(comps, [0.0, 0.0], PAD_WIDTH, hmesh, scale_E=scale)
        job = run_model(m, f"spring_rigid_freq_h{hmesh*1000:g}mm", "verify", wo, nmodes=4)
        entry = {"mesh_h": hmesh}
        if job:
            f = parse_eigen(job)
            entry["frequencies_hz"] = f
            entry["f1_err_percent"] = 100 * (f[0] / f_exact - 1)
            print("spring freq", hmesh, f[:3], f_exact, flush=True)
        # static: total vertical force F on B's tip edge, consistent nodal loads
        F = 1e-3
        tip = plates[1]["outboard"]
        s = np.array([v for v, _ in tip])
        wts = np.zeros(len(s))
        for a in range(0, len(s) - 1, 2):
            L = s[a + 2] - s[a]
            wts[a] += L / 6
            wts[a + 1] += 2 * L / 3
            wts[a + 2] += L / 6
        wts *= F / wts.sum()
        loads = [(n, 3, float(wv)) for (_, n), wv in zip(tip, wts)]
        deck = os.path.join(HERE, "verify", f"spring_rigid_static_h{hmesh*1000:g}mm.inp")
        aux = m.aux
        m.write(deck, step="static", static_loads=loads, node_print="NAUX")
        if not wo:
            job = run_ccx(deck)
            u = parse_node_print(job, set(aux))
            phis_in = [u[a][0] for a in aux[0::2]]
            phis_out = [u[a][0] for a in aux[1::2]]
            rel = [po - pi for pi, po in zip(phis_in, phis_out)]
            M = F * l
            exact = M / (N * K)
            entry["static"] = {"tip_force_N": F, "moment_Nm": M, "rotation_exact_rad": exact,
                               "pad_relative_rotations_rad": rel,
                               "err_percent": [100 * (r / exact - 1) for r in rel]}
            print("spring static", hmesh, rel, exact, flush=True)
        out["cases"][f"h={hmesh}"] = entry
    res["spring_rigid_plate"] = out


def duke_comps(thb, thc):
    return DUKE, [0.0, thb, thc]


def study_duke(res, wo, pad_width=PAD_WIDTH, meshes=DUKE_MESHES, etype="S8R", key="duke",
               configs=DUKE_CONFIGS, keep_decks_for=None):
    out = res.setdefault(key, {"element": etype, "pad_width_m": pad_width,
                               "spring_N_m_per_rad": [DUKE[1]["hinge"]["stiffness"],
                                                      DUKE[2]["hinge"]["stiffness"]],
                               "configs": {}})
    for thb, thc in configs:
        ck = f"thetaB={thb:g},thetaC={thc:g}"
        cfg = out["configs"].setdefault(ck, {"theta_B_deg": thb, "theta_C_deg": thc,
                                             "meshes": {}})
        for h in meshes:
            m, plates = chain_model(DUKE, [0.0, thb, thc], pad_width, h, etype)
            name = f"duke_{etype}_w{pad_width*1000:g}mm_B{thb:g}_C{thc:g}_h{h*1000:g}mm"
            job = run_model(m, name, "decks", wo)
            if job is None:
                continue
            f = parse_eigen(job)
            nel = sum(len(p["elems"]) for p in plates)
            nn = sum(p["n_nodes"] for p in plates)
            cfg["meshes"][f"h={h*1000:g}mm"] = {
                "target_element_size_m": h, "elements": nel, "shell_nodes": nn,
                "elements_per_component": {p["name"]: len(p["elems"]) for p in plates},
                "frequencies_hz": f}
            print(key, ck, h, nel, ["%.4f" % v for v in f], flush=True)
            save(res)


def study_knots(res, wo, meshes=DUKE_MESHES):
    """Size of the knot artefact in the duke model: hinge springs off
    (K = 1e-9), pad translations tied, with vs without the knot-generating
    dummy beams (theta_B = 30, theta_C = 0)."""
    import copy
    comps = copy.deepcopy(DUKE)
    for c in comps[1:]:
        c["hinge"]["stiffness"] = 1e-9
    out = res.setdefault("knot_artefact_duke", {
        "description": "duke theta_B=30, theta_C=0, pad_width 0.01, springs off (K=1e-9): "
                       "elastic frequencies (the two zero hinge-rotation modes dropped) with "
                       "the knot-generating dummy beams divided by those without "
                       "(translations-only pads, no knots)", "meshes": {}})
    for h in meshes:
        fs = {}
        for tag, sp in (("knots", True), ("noknots", False)):
            m, plates = chain_model(comps, [0.0, 30.0, 0.0], PAD_WIDTH, h, springs=sp)
            job = run_model(m, f"knot_{tag}_h{h*1000:g}mm", "verify", wo, nmodes=N_MODES + 2)
            if job is None:
                return
            # the first two modes are the two free hinge rotations (K ~ 0): drop
            fs[tag] = parse_eigen(job)[2:]
        d = [100 * (a / b - 1) for a, b in zip(fs["knots"], fs["noknots"])]
        out["meshes"][f"h={h*1000:g}mm"] = {"with_knots_hz": fs["knots"],
                                             "without_knots_hz": fs["noknots"],
                                             "diff_percent": d}
        print("knot artefact", h, ["%.3f%%" % v for v in d], flush=True)
        save(res)


def richardson(f_coarse, f_mid, f_fine):
    """Per mode: observed order p (mesh ratio 2), extrapolated value and the
    estimated error of the finest mesh. p is clipped to [0.5, 4]."""
    out = []
    for a, b, c in zip(f_coarse, f_mid, f_fine):
        d1, d2 = a - b, b - c
        if d1 * d2 <= 0 or abs(d2) < 1e-12:
            out.append({"order": None, "extrapolated_hz": c,
                        "est_error_of_finest_percent": 100 * abs(d2) / c})
            continue
        p = min(4.0, max(0.5, math.log(d1 / d2) / math.log(2.0)))
        ext = c - d2 / (2 ** p - 1)
        out.append({"order": p, "extrapolated_hz": ext,
                    "est_error_of_finest_percent": 100 * (c - ext) / ext})
    return out


def postprocess(res):
    """Converged values. The pad ends are singular points of the edge tie
    (tied / free edge junctions, crack-like), so the asymptotic order of the
    frequency error is 1; the fitted order of the 10/5/2.5 mm triple is
    1.2-1.9, that of 5/2.5/1.67 mm (one configuration, checked) 1.1-1.4.
    converged = mean of (a) Richardson with order 1 from 5 and 2.5 mm and
    (b) Richardson with the fitted order (10/5/2.5 mm, or the order of the
    main study for two-mesh studies); uncertainty = half their spread."""
    for key in ("duke", "duke_pad5mm"):
        if key not in res:
            continue
        for ck, cfg in res[key]["configs"].items():
            ms = cfg["meshes"]
            if not all(f"h={h*1000:g}mm" in ms for h in DUKE_MESHES[1:]):
                continue
            fm, ff = (ms[f"h={h*1000:g}mm"]["frequencies_hz"] for h in DUKE_MESHES[1:])
            if f"h={DUKE_MESHES[0]*1000:g}mm" in ms:
                fc = ms[f"h={DUKE_MESHES[0]*1000:g}mm"]["frequencies_hz"]
                rich = richardson(fc, fm, ff)
                src = "fitted on 10/5/2.5 mm"
            else:
                main = res.get("duke", {}).get("configs", {}).get(ck, {}).get("extrapolation")
                if not main:
                    continue
                rich = []
                for i, (b_, c_) in enumerate(zip(fm, ff)):
                    p = main["fitted_order"][i] or 1.0
                    rich.append({"order": p, "extrapolated_hz": c_ - (b_ - c_) / (2 ** p - 1)})
                src = "order of the pad 0.01 m S8R study, same configuration"
            conv, unc, err = [], [], []
            for i, (b_, c_) in enumerate(zip(fm, ff)):
                e1 = 2 * c_ - b_
                e2 = rich[i]["extrapolated_hz"]
                cv = 0.5 * (e1 + e2)
                conv.append(cv)
                unc.append(100 * abs(e1 - e2) / 2 / cv)
                err.append(100 * (c_ - cv) / cv)
            cfg["extrapolation"] = {
                "method": "mean of Richardson order 1 (5, 2.5 mm) and Richardson with order " + src,
                "fitted_order": [r["order"] for r in rich],
                "order1_hz": [2 * c_ - b_ for b_, c_ in zip(fm, ff)],
                "fitted_order_hz": [r["extrapolated_hz"] for r in rich]}
            cfg["converged_hz"] = conv
            cfg["converged_uncertainty_percent"] = unc
            k4 = f"h={DUKE_MESHES[-1] / 1.5 * 1000:g}mm"
            if k4 in ms:
                # check: generalised Richardson on 5 / 2.5 / 1.667 mm (order fitted)
                hs = [DUKE_MESHES[1], DUKE_MESHES[2], DUKE_MESHES[2] / 1.5]
                f4 = ms[k4]["frequencies_hz"]
                chk = []
                for i in range(len(f4)):
                    y = [fm[i], ff[i], f4[i]]
                    R = (y[0] - y[1]) / (y[1] - y[2])
                    g = lambda p: (hs[0] ** p - hs[1] ** p) / (hs[1] ** p - hs[2] ** p) - R
                    lo, hi = 0.3, 6.0
                    if g(lo) * g(hi) > 0:
                        chk.append(None)
                        continue
                    for _ in range(200):
                        mid = 0.5 * (lo + hi)
                        lo, hi = (lo, mid) if g(lo) * g(mid) <= 0 else (mid, hi)
                    p = 0.5 * (lo + hi)
                    C = (y[1] - y[2]) / (hs[1] ** p - hs[2] ** p)
                    fi = y[2] - C * hs[2] ** p
                    chk.append({"order": p, "extrapolated_hz": fi,
                                "vs_converged_percent": 100 * (fi / conv[i] - 1)})
                cfg["check_with_1p67mm_mesh"] = chk
            cfg["finest_2p5mm_error_percent"] = err


FW = os.environ.get("FW", os.path.join(HERE, "..", "..", "..", "target", "release", "fw"))


def study_fw(res):
    """foldwing's current tool (paper formulation) for comparison, if built."""
    if not os.path.exists(FW):
        print("fw binary not found; comparison skipped", flush=True)
        return
    out = {"binary": os.path.abspath(FW), "cases": {},
           "note": "foldwing's current (paper) formulation: point springs, vertical-only "
                   "hinge constraint; 'fw modes' system frequencies, compared index by index "
                   "(mode shapes not matched)"}
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(FW))))
    g = subprocess.run(["git", "-C", repo, "rev-parse", "HEAD"], capture_output=True, text=True)
    d = subprocess.run(["git", "-C", repo, "status", "--porcelain", "--untracked-files=no"],
                       capture_output=True, text=True)
    if g.returncode == 0:
        out["source_commit"] = g.stdout.strip()
        out["working_tree_modified"] = bool(d.stdout.strip())
    out["binary_mtime"] = datetime.datetime.fromtimestamp(os.path.getmtime(FW)).isoformat()
    for thb, thc in ((0.0, 0.0), (30.0, 0.0)):
        r = subprocess.run([FW, "modes", "--set", f"B.fold_angle={thb:g}", "--set",
                            f"C.fold_angle={thc:g}", "--json"], capture_output=True, text=True)
        if r.returncode != 0:
            print("fw failed:", r.stderr[:500], flush=True)
            return
        f = json.loads(r.stdout)["system"]["frequencies_hz"][:N_MODES]
        ck = f"thetaB={thb:g},thetaC={thc:g}"
        entry = {"fw_system_hz": f}
        cfg = res.get("duke", {}).get("configs", {}).get(ck)
        if cfg and "converged_hz" in cfg:
            c = cfg["converged_hz"]
            entry["ccx_converged_hz"] = c
            entry["fw_minus_ccx_percent"] = [100 * (a / b - 1) for a, b in zip(f, c)]
        out["cases"][ck] = entry
    res["foldwing_comparison"] = out


def tables(res):
    """Markdown tables of reference.json (pasted into README.md)."""
    L = []
    for key, title in (("duke", "S8R, pad_width 0.01 m"), ("duke_pad5mm", "S8R, pad_width 0.005 m"),
                       ("duke_S4", "S4, pad_width 0.01 m")):
        if key not in res:
            continue
        for ck, cfg in res[key]["configs"].items():
            ms = cfg["meshes"]
            names = [k for k in (f"h={h*1000:g}mm" for h in DUKE_MESHES + [0.0025 / 1.5])
                     if k in ms]
            L.append(f"\n**{title}, {ck}** (Hz)\n")
            hdr = "| mode | " + " | ".join(f"{n} ({ms[n]['elements']} el.)" for n in names)
            if "converged_hz" in cfg:
                hdr += " | converged (extrapolated) | error of 2.5 mm |"
            else:
                hdr += " |"
            L.append(hdr)
            L.append("|" + "---|" * (hdr.count("|") - 1))
            for i in range(N_MODES):
                row = f"| {i+1} | " + " | ".join(f"{ms[n]['frequencies_hz'][i]:.4f}" for n in names)
                if "converged_hz" in cfg:
                    row += (f" | {cfg['converged_hz'][i]:.3f} ± "
                            f"{cfg['converged_uncertainty_percent'][i]:.2f} % | "
                            f"{cfg['finest_2p5mm_error_percent'][i]:+.2f} % |")
                else:
                    row += " |"
                L.append(row)
    if "duke_S4" in res and "duke" in res:
        L.append("\n**S4 vs S8R** (S4 frequency / S8R converged − 1, %)\n")
        L.append("| config | mesh | " + " | ".join(f"f{i+1}" for i in range(N_MODES)) + " |")
        L.append("|" + "---|" * (N_MODES + 2))
        for ck, cfg in res["duke_S4"]["configs"].items():
            ref = res["duke"]["configs"][ck].get("converged_hz")
            if not ref:
                continue
            for mk, mv in cfg["meshes"].items():
                d = [100 * (a / b - 1) for a, b in zip(mv["frequencies_hz"], ref)]
                L.append(f"| {ck} | {mk} | " + " | ".join(f"{v:+.2f}" for v in d) + " |")
    return "\n".join(L)


WRITE_ONLY = False


def save(res):
    if WRITE_ONLY:
        return
    res["meta"] = {"calculix_version": ccx_version(), "date": datetime.date.today().isoformat(),
                   "generator": "generate.py", "modes": N_MODES}
    with open(os.path.join(HERE, "reference.json"), "w") as f:
        json.dump(res, f, indent=1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", default=None)
    ap.add_argument("--write-only", action="store_true")
    ap.add_argument("--tables", action="store_true", help="print markdown tables and exit")
    ap.add_argument("--configs", default=None,
                    help="duke configurations 'thB:thC;thB:thC' (default all four)")
    ap.add_argument("--meshes", default=None,
                    help="comma-separated element sizes [m] for the duke study (default all)")
    a = ap.parse_args()
    path = os.path.join(HERE, "reference.json")
    res = json.load(open(path)) if os.path.exists(path) else {}
    if a.tables:
        postprocess(res)
        print(tables(res))
        return
    groups = a.only.split(",") if a.only else ["leissa", "hinge", "spring", "duke", "knots",
                                                "s4", "pad005", "check4"]
    wo = a.write_only
    global WRITE_ONLY
    WRITE_ONLY = wo
    if "leissa" in groups:
        study_leissa(res, wo); save(res)
    if "hinge" in groups:
        study_hinge(res, wo); save(res)
    if "spring" in groups:
        study_spring(res, wo); save(res)
    if "duke" in groups:
        ms = [float(v) for v in a.meshes.split(",")] if a.meshes else DUKE_MESHES
        cf = ([tuple(float(x) for x in c.split(":")) for c in a.configs.split(";")]
              if a.configs else DUKE_CONFIGS)
        study_duke(res, wo, meshes=ms, configs=cf)
    if "check4" in groups:
        # a fourth, finer mesh (2.5 mm / 1.5) for one configuration: checks the
        # extrapolation (about 6 min and 5 GB with one thread)
        study_duke(res, wo, meshes=[DUKE_MESHES[-1] / 1.5], configs=[(30.0, 0.0)])
    if "knots" in groups:
        study_knots(res, wo)
    if "s4" in groups:
        study_duke(res, wo, meshes=[0.005, 0.0025], etype="S4", key="duke_S4",
                   configs=[(30.0, 0.0), (0.0, 0.0)])
    if "pad005" in groups:
        study_duke(res, wo, pad_width=PAD_WIDTH_ALT, meshes=[0.005, 0.0025],
                   key="duke_pad5mm")
    postprocess(res)
    if "fw" in groups or not a.only:
        study_fw(res)
    save(res)


if __name__ == "__main__":
    main()
