"""Pure mesh generators: the flat bladder (Z-folded, with fold ties) and the
canonical verification shapes (clamped disk, square pillow, closed cylinder).

Every generator returns a :class:`MembraneMesh`: a stress-free rest
configuration, an initial configuration, consistently oriented triangles
(outward normals for closed chambers), a chamber id per triangle, a per-DOF
fixed mask, named rigid node sets and the fold ties (node pairs that share
their degrees of freedom until the tie releases).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "MembraneMesh",
    "mesh_disk",
    "mesh_cylinder_closed",
    "mesh_pillow",
    "mesh_bladder",
    "mesh_octahedron_sphere",
]


@dataclass(frozen=True)
class MembraneMesh:
    """A membrane mesh (SI units).

    Attributes
    ----------
    rest_m : (n, 3) stress-free positions (each triangle's rest shape).
    x0_m : (n, 3) initial positions.
    triangles : (m, 3) node indices, oriented so normals point out of the chamber.
    chamber : (m,) chamber id per triangle (-1: bounds no chamber).
    fixed : (n, 3) True where a degree of freedom is held at its initial value.
    axis : (m, 3) material longitudinal direction of each triangle in the rest state.
    node_sets : named rigid node sets (sealing ends, connectors, hydrophones).
    ties : per fold tie, a (k, 2) array of node pairs merged while the tie holds.
    tie_chambers : per fold tie, the two chambers it separates.
    tie_loops : per fold tie, the closed loop of nodes its opening is bounded by once it
        has released (seam node, top-sheet tie nodes, seam node, bottom-sheet tie nodes
        back), ordered so that a fan over it faces out of the tie's first chamber.
    contact_ref_m : (n, 3) positions in which rest distance excludes contact pairs (the
        same patch of film); default ``rest_m``. The bladder uses the position along the
        tube only: its stacked fold layers contact each other, the two sheets of one
        chamber (kept apart by their pressure) and the sheets at a tie line do not.
    node_layer, tri_layer : contact layers; a node never contacts a triangle of its own
        layer (default: every node and triangle its own layer). The bladder's layers are
        its fold segments: the stacked layers of the Z-fold contact each other.
    element_size_m : nominal edge length.
    origin_set : the node set whose centroid is the origin of reported set positions (the
        bladder's sealing end: the tube frame of :class:`InflationResult`), or None.
    """

    rest_m: np.ndarray
    x0_m: np.ndarray
    triangles: np.ndarray
    chamber: np.ndarray
    fixed: np.ndarray
    axis: np.ndarray
    element_size_m: float
    node_sets: dict = field(default_factory=dict)
    ties: tuple = ()
    tie_chambers: tuple = ()
    tie_loops: tuple = ()
    contact_ref_m: np.ndarray | None = None
    node_layer: np.ndarray | None = None
    tri_layer: np.ndarray | None = None
    origin_set: str | None = None

    def set_positions(self, x: np.ndarray) -> list[list[float]]:
        """Centroid of each node set at positions ``x``, from the origin set's centroid."""
        o = np.mean(x[self.node_sets[self.origin_set]], axis=0) if self.origin_set else np.zeros(3)
        return [(np.mean(x[i], axis=0) - o).tolist() for i in self.node_sets.values()]

    @property
    def length_m(self) -> float | None:
        """Rest length of a tube (its extent along x), None without both end sets."""
        if "inlet_end" not in self.node_sets or "far_end" not in self.node_sets:
            return None
        return float(np.ptp(self.rest_m[:, 0]))

    def extension_m(self, x: np.ndarray) -> float | None:
        """Distance from the inlet end's centroid to the far end's at ``x`` (None without both
        end sets): a tube has unfolded once it nears its length."""
        if "inlet_end" not in self.node_sets or "far_end" not in self.node_sets:
            return None
        a = np.mean(x[self.node_sets["inlet_end"]], axis=0)
        return float(np.linalg.norm(np.mean(x[self.node_sets["far_end"]], axis=0) - a))

    def fold_angles_deg(self, x: np.ndarray) -> np.ndarray:
        """Angle at each fold tie between the segment before it and the one after (deg; 0 in a
        straight line, 180 folded back), the segments taken as the chords between consecutive
        rigid sets along the tube (inlet end, the ties, far end)."""
        names = ["inlet_end"] + [f"tie_{k + 1}" for k in range(len(self.ties))] + ["far_end"]
        if not self.ties or any(n not in self.node_sets for n in names):
            return np.zeros(len(self.ties))
        c = np.array([np.mean(x[self.node_sets[n]], axis=0) for n in names])
        d = np.diff(c, axis=0)
        d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)
        return np.degrees(np.arccos(np.clip(np.sum(d[:-1] * d[1:], axis=1), -1.0, 1.0)))

    def ties_routed(self, x: np.ndarray, held, angle_deg: float | None) -> np.ndarray:
        """Per tie, whether the angle threshold releases it at ``x``: the tie before it has
        released and the fold there lies within ``angle_deg`` of straight (all False without a
        threshold; the first tie releases on pressure only)."""
        out = np.zeros(len(self.ties), bool)
        if angle_deg is None or len(self.ties) < 2:
            return out
        ang = self.fold_angles_deg(x)
        for k in range(1, len(self.ties)):
            out[k] = (not held[k - 1]) and ang[k - 1] <= angle_deg
        return out

    @property
    def n_nodes(self) -> int:
        return self.rest_m.shape[0]

    @property
    def n_chambers(self) -> int:
        return int(self.chamber.max()) + 1 if self.chamber.size and self.chamber.max() >= 0 else 0


def _zip_rings(inner: np.ndarray, a_in: np.ndarray, outer: np.ndarray, a_out: np.ndarray):
    """Triangulate the band between two closed rings (indices sorted by angle).

    Advances along whichever ring's next node has the smaller angle; triangles are
    counter-clockwise seen from +z when the angles increase counter-clockwise.
    """
    ni, no = len(inner), len(outer)
    tris = []
    i = j = 0
    ai = np.concatenate([a_in, a_in[:1] + 2 * math.pi])
    ao = np.concatenate([a_out, a_out[:1] + 2 * math.pi])
    while i < ni or j < no:
        if j < no and (i >= ni or ao[j + 1] <= ai[i + 1]):
            tris.append((inner[i % ni], outer[j % no], outer[(j + 1) % no]))
            j += 1
        else:
            tris.append((inner[i % ni], outer[j % no], inner[(i + 1) % ni]))
            i += 1
    return tris


def _disk_nodes_tris(radius_m: float, n_rings: int, n_outer: int, offset: int = 0):
    """Polar-structured disk in the z = 0 plane, normals +z. Ring 0 is the centre."""
    pts = [(0.0, 0.0)]
    rings = [np.array([0])]
    angles = [np.array([0.0])]
    for i in range(1, n_rings + 1):
        c = max(6, int(round(n_outer * i / n_rings))) if i < n_rings else n_outer
        th = 2 * math.pi * np.arange(c) / c + (0.5 * math.pi / c if i % 2 else 0.0)
        if i == n_rings:
            th = 2 * math.pi * np.arange(c) / c
        r = radius_m * i / n_rings
        start = len(pts)
        pts.extend(zip(r * np.cos(th), r * np.sin(th)))
        rings.append(np.arange(start, start + c))
        angles.append(th)
    tris = []
    c1 = len(rings[1])
    for j in range(c1):
        tris.append((0, rings[1][j], rings[1][(j + 1) % c1]))
    for i in range(1, n_rings):
        tris.extend(_zip_rings(rings[i], angles[i], rings[i + 1], angles[i + 1]))
    p = np.zeros((len(pts), 3))
    p[:, :2] = np.asarray(pts)
    return p, np.asarray(tris, dtype=np.int64) + offset, [r + offset for r in rings]


def mesh_disk(radius_m: float, element_size_m: float) -> MembraneMesh:
    """Clamped circular membrane: flat disk in z = 0, boundary ring fixed, normal +z."""
    n_rings = max(2, int(math.ceil(radius_m / element_size_m)))
    n_outer = max(6, int(round(2 * math.pi * radius_m / element_size_m)))
    p, tris, rings = _disk_nodes_tris(radius_m, n_rings, n_outer)
    fixed = np.zeros((len(p), 3), dtype=bool)
    fixed[rings[-1]] = True
    axis = np.tile([1.0, 0.0, 0.0], (len(tris), 1))
    return MembraneMesh(p, p.copy(), tris, np.zeros(len(tris), np.int64), fixed, axis,
                        radius_m / n_rings, node_sets={"centre": np.array([0]),
                                                       "rim": rings[-1]})


def mesh_cylinder_closed(radius_m: float, length_m: float, element_size_m: float, *,
                         axial_element_size_m: float | None = None,
                         cap_bulge_m: float = 0.0) -> MembraneMesh:
    """Closed circular cylinder (axis z, from 0 to ``length_m``) with flat end caps.

    The rest state is the round, stress-free cylinder. Rigid modes are removed by
    fixing the bottom cap centre, the top cap centre's x, y and one node's y.
    ``cap_bulge_m`` domes the caps outward in the initial state only (a start
    closer to the pressurised shape; the rest state stays flat).
    """
    n_th = max(12, int(round(2 * math.pi * radius_m / element_size_m)))
    n_z = max(2, int(round(length_m / (axial_element_size_m or element_size_m))))
    th = 2 * math.pi * np.arange(n_th) / n_th
    z = np.linspace(0.0, length_m, n_z + 1)
    lat = np.zeros(((n_z + 1) * n_th, 3))
    for k in range(n_z + 1):
        lat[k * n_th:(k + 1) * n_th] = np.c_[radius_m * np.cos(th), radius_m * np.sin(th),
                                              np.full(n_th, z[k])]
    tris = []
    for k in range(n_z):
        for j in range(n_th):
            a, b = k * n_th + j, k * n_th + (j + 1) % n_th
            c, d = a + n_th, b + n_th
            # one diagonal direction everywhere: every lateral node is equivalent
            # (valence 6), so the uniform expansion is the discrete solution
            tris += [(a, b, d), (a, d, c)]
    tris = np.asarray(tris, dtype=np.int64)  # outward: (b - a) x (c - a) points out
    n_rings = max(2, int(math.ceil(radius_m / element_size_m)))
    caps = []
    nodes = [lat]
    offset = len(lat)
    centres = []
    for end in (0, 1):
        p, ct, rings = _disk_nodes_tris(radius_m, n_rings, n_th, offset=0)
        interior = np.arange(len(p) - n_th)
        ring_nodes = np.arange(n_th) + (end * n_z * n_th)
        remap = np.empty(len(p), np.int64)
        remap[interior] = offset + interior
        remap[len(p) - n_th:] = ring_nodes
        q = p[interior].copy()
        q[:, 2] = end * length_m
        nodes.append(q)
        ct = remap[ct]
        if end == 0:
            ct = ct[:, [0, 2, 1]]  # bottom cap normal -z
        caps.append(ct)
        centres.append(offset)
        offset += len(interior)
    x = np.vstack(nodes)
    x0 = x.copy()
    cap_nodes = np.arange(len(lat), len(x))
    rr = np.hypot(x[cap_nodes, 0], x[cap_nodes, 1]) / radius_m
    sgn = np.where(x[cap_nodes, 2] > 0.5 * length_m, 1.0, -1.0)
    x0[cap_nodes, 2] += sgn * cap_bulge_m * (1.0 - rr**2)
    tris = np.vstack([tris] + caps)
    fixed = np.zeros((len(x), 3), dtype=bool)
    fixed[centres[0]] = True
    fixed[centres[1], :2] = True
    fixed[n_z // 2 * n_th, 1] = True
    axis = np.tile([0.0, 0.0, 1.0], (len(tris), 1))
    mid = (n_z // 2) * n_th + np.arange(n_th)
    return MembraneMesh(x, x0, tris, np.zeros(len(tris), np.int64), fixed, axis,
                        element_size_m, node_sets={"mid_ring": mid,
                                                   "caps_centre": np.array(centres)})


def mesh_pillow(side_m: float, n_cells: int, *, bulge_m: float = 0.0) -> MembraneMesh:
    """Square pillow: two square sheets (side ``side_m``) seamed along their edges.

    Rest state flat (both sheets in z = 0). ``bulge_m`` lifts the sheets apart by a
    sine bump in the initial state. Union-jack triangulation (symmetric).
    """
    n = n_cells
    g = np.linspace(-side_m / 2, side_m / 2, n + 1)
    X, Y = np.meshgrid(g, g, indexing="ij")
    idx_top = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    boundary = np.zeros((n + 1, n + 1), bool)
    boundary[[0, -1], :] = True
    boundary[:, [0, -1]] = True
    idx_bot = idx_top.copy()
    n_int = int((~boundary).sum())
    idx_bot[~boundary] = (n + 1) ** 2 + np.arange(n_int)
    rest = np.zeros(((n + 1) ** 2 + n_int, 3))
    rest[idx_top.ravel(), 0] = X.ravel()
    rest[idx_top.ravel(), 1] = Y.ravel()
    rest[idx_bot.ravel(), 0] = X.ravel()
    rest[idx_bot.ravel(), 1] = Y.ravel()
    tris = []
    for idx, flip in ((idx_top, False), (idx_bot, True)):
        for i in range(n):
            for j in range(n):
                a, b, c, d = idx[i, j], idx[i + 1, j], idx[i, j + 1], idx[i + 1, j + 1]
                if (i < n // 2) == (j < n // 2):
                    t = [(a, b, d), (a, d, c)]
                else:
                    t = [(a, b, c), (b, d, c)]
                if flip:
                    t = [(p, r, q) for p, q, r in t]
                tris += t
    tris = np.asarray(tris, dtype=np.int64)
    x0 = rest.copy()
    if bulge_m > 0:
        bump = bulge_m * np.cos(np.pi * X / side_m) * np.cos(np.pi * Y / side_m)
        x0[idx_top.ravel(), 2] = bump.ravel()
        x0[idx_bot.ravel(), 2] = -bump.ravel()
    c = n // 2
    fixed = np.zeros((len(rest), 3), bool)
    fixed[idx_bot[c, c]] = True
    fixed[idx_top[c, c], :2] = True
    fixed[idx_top[-1, c], 1] = True
    axis = np.tile([1.0, 0.0, 0.0], (len(tris), 1))
    return MembraneMesh(rest, x0, tris, np.zeros(len(tris), np.int64), fixed, axis,
                        side_m / n, node_sets={"top_centre": np.array([idx_top[c, c]]),
                                               "bottom_centre": np.array([idx_bot[c, c]])})


def _midline(s: np.ndarray, ties_s: np.ndarray, length_m: float, r_f: float):
    """Z-fold mid-line in the x-z plane: straight segments joined by semicircles of
    radius ``r_f`` centred (in arc length) on the ties. Returns position, normal."""
    arc = math.pi * r_f
    # breakpoints: straight, arc, straight, arc, ...
    pieces = []  # (s0, s1, kind, theta0, kappa)
    s0 = 0.0
    theta = 0.0
    for k, t in enumerate(ties_s):
        pieces.append((s0, t - arc / 2, "line", theta, 0.0))
        kappa = (1.0 if k % 2 == 0 else -1.0) / r_f
        pieces.append((t - arc / 2, t + arc / 2, "arc", theta, kappa))
        theta = theta + math.pi * (1.0 if k % 2 == 0 else -1.0)
        s0 = t + arc / 2
    pieces.append((s0, length_m, "line", theta, 0.0))
    starts = []
    pos = np.zeros(2)
    for s_a, s_b, kind, th, kap in pieces:
        starts.append(pos.copy())
        ds = s_b - s_a
        if kind == "line":
            pos = pos + ds * np.array([math.cos(th), math.sin(th)])
        else:
            th1 = th + kap * ds
            pos = pos + np.array([(math.sin(th1) - math.sin(th)) / kap,
                                  -(math.cos(th1) - math.cos(th)) / kap])
    out = np.zeros((len(s), 2))
    nrm = np.zeros((len(s), 2))
    for (s_a, s_b, kind, th, kap), p0 in zip(pieces, starts):
        m = (s >= s_a - 1e-15) & (s <= s_b + 1e-15)
        u = s[m] - s_a
        if kind == "line":
            ang = np.full(u.shape, th)
            out[m] = p0 + u[:, None] * np.array([math.cos(th), math.sin(th)])
        else:
            ang = th + kap * u
            out[m, 0] = p0[0] + (np.sin(ang) - math.sin(th)) / kap
            out[m, 1] = p0[1] - (np.cos(ang) - math.cos(th)) / kap
        nrm[m, 0] = -np.sin(ang)
        nrm[m, 1] = np.cos(ang)
    return out, nrm


def _bladder_lines(flat_width_m: float, segments_m, element_size_m: float) -> tuple[np.ndarray, int]:
    """The flat bladder's grid: its lines across the tube (arc length s) and its divisions across."""
    ends = np.cumsum(segments_m)
    s_lines = [0.0]
    for a, b in zip(np.r_[0.0, ends[:-1]], ends):
        k = max(2, int(round((b - a) / element_size_m)))
        s_lines.extend(list(np.linspace(a, b, k + 1)[1:]))
    return np.asarray(s_lines), max(2, int(round(flat_width_m / element_size_m)))


def bladder_element_count(flat_width_m: float, segments_m, element_size_m: float) -> int:
    """Triangles of :func:`mesh_bladder` for these arguments, without building it (a scene's
    check that its resolution is affordable): two sheets of the grid's cells, two triangles each."""
    s_lines, ny = _bladder_lines(flat_width_m, segments_m, element_size_m)
    return 4 * (len(s_lines) - 1) * ny


def mesh_bladder(flat_width_m: float, segments_m: tuple[float, ...], element_size_m: float, *,
                 fold: bool = True, layer_gap_m: float = 1.0e-3, lens_m: float = 2.0e-4,
                 seal_m: float = 0.0, downstream_lens_fraction: float = 0.1) -> MembraneMesh:
    """Flat bladder (two sheets seamed along all edges) of the given segments.

    The rest state is flat: rest coordinates (s along the tube, y across, 0).
    With ``fold`` the initial state is the Z-fold: segments stacked
    ``layer_gap_m`` apart (mid-line semicircles at the ties); the two sheets open
    into a lens of height ``lens_m`` in the inlet chamber and ``downstream_lens_fraction``
    of that in the others, closing at ties and seams.
    Each segment is a chamber; tie k joins chambers k and k + 1. The inlet end
    (s = 0) and a band ``seal_m`` after it are fixed (the sealing end, a rigid set).
    """
    L = float(sum(segments_m))
    W = flat_width_m
    ties_s = np.cumsum(segments_m)[:-1]
    s_lines, ny = _bladder_lines(flat_width_m, segments_m, element_size_m)
    y_lines = np.linspace(0.0, W, ny + 1)
    ns = len(s_lines)
    idx_top = np.arange(ns * (ny + 1)).reshape(ns, ny + 1)
    boundary = np.zeros((ns, ny + 1), bool)
    boundary[[0, -1], :] = True
    boundary[:, [0, -1]] = True
    idx_bot = idx_top.copy()
    n_int = int((~boundary).sum())
    idx_bot[~boundary] = ns * (ny + 1) + np.arange(n_int)
    S, Y = np.meshgrid(s_lines, y_lines, indexing="ij")
    n_nodes = ns * (ny + 1) + n_int
    rest = np.zeros((n_nodes, 3))
    sheet = np.zeros(n_nodes)  # +1 top, -1 bottom, 0 seam
    for idx, sg in ((idx_top, 1.0), (idx_bot, -1.0)):
        rest[idx.ravel(), 0] = S.ravel()
        rest[idx.ravel(), 1] = Y.ravel()
        sheet[idx.ravel()] = sg
    sheet[idx_top[boundary]] = 0.0
    tris = []
    for idx, flip in ((idx_top, False), (idx_bot, True)):
        for i in range(ns - 1):
            for j in range(ny):
                a, b, c, d = idx[i, j], idx[i + 1, j], idx[i, j + 1], idx[i + 1, j + 1]
                t = [(a, b, d), (a, d, c)] if (i + j) % 2 == 0 else [(a, b, c), (b, d, c)]
                if flip:
                    t = [(p, r, q) for p, q, r in t]
                tris += t
    tris = np.asarray(tris, dtype=np.int64)
    cs = rest[tris, 0].mean(axis=1)
    chamber = np.searchsorted(ties_s, cs).astype(np.int64)
    # lens profile (zero at seams, ends and ties)
    bounds = np.r_[0.0, ties_s, L]
    seg = np.clip(np.searchsorted(ties_s, rest[:, 0]), 0, len(segments_m) - 1)
    u = (rest[:, 0] - bounds[seg]) / (bounds[seg + 1] - bounds[seg])
    zeta = 0.5 * lens_m * np.sin(np.pi * rest[:, 1] / W) * np.sin(np.pi * u) * sheet
    # the inlet chamber opens into the full lens; the others hold a thin film of water
    # (``downstream_lens_fraction`` of it): thin enough to bend over the inflating chamber
    # below without stretching their sheets (strain ~ lens / bend radius), wet so that they
    # merge without a pressure jump when their tie releases
    zeta = np.where(seg == 0, zeta, downstream_lens_fraction * zeta)
    x0 = np.zeros_like(rest)
    if fold and len(ties_s):
        xz, nrm = _midline(rest[:, 0], ties_s, L, 0.5 * layer_gap_m)
        x0[:, 0] = xz[:, 0] + zeta * nrm[:, 0]
        x0[:, 2] = xz[:, 1] + zeta * nrm[:, 1]
    else:
        x0[:, 0] = rest[:, 0]
        x0[:, 2] = zeta
    x0[:, 1] = rest[:, 1]
    fixed = np.zeros((n_nodes, 3), bool)
    inlet = np.unique(np.r_[idx_top[s_lines <= seal_m + 1e-12].ravel(),
                            idx_bot[s_lines <= seal_m + 1e-12].ravel()])
    fixed[inlet] = True
    ties = []
    tie_ch = []
    loops = []
    # rigid sets in order along the tube: sealing end, the tie lines (connectors), far end
    sets = {"inlet_end": np.unique(np.r_[idx_top[0], idx_bot[0]])}
    for k, t in enumerate(ties_s):
        i = int(np.argmin(np.abs(s_lines - t)))
        ties.append(np.c_[idx_top[i, 1:-1], idx_bot[i, 1:-1]])
        tie_ch.append((k, k + 1))
        # across the tube (+y) on the bottom sheet, back (-y) on the top one: seen from the
        # tie's first chamber (s < t) the loop turns counter-clockwise about +s
        loops.append(np.r_[idx_bot[i, :], idx_top[i, -2:0:-1]].astype(np.int64))
        sets[f"tie_{k + 1}"] = np.unique(np.r_[idx_top[i], idx_bot[i]])
    sets["far_end"] = np.unique(np.r_[idx_top[-1], idx_bot[-1]])
    axis = np.tile([1.0, 0.0, 0.0], (len(tris), 1))
    # contact is between the stacked layers of the fold: exclude by distance along the tube
    # only (the two sheets of one chamber, the seams and the tie lines never contact)
    cref = np.c_[rest[:, 0], np.zeros(n_nodes), np.zeros(n_nodes)]
    return MembraneMesh(rest, x0, tris, chamber, fixed, axis, element_size_m,
                        node_sets=sets, origin_set="inlet_end",
                        ties=tuple(ties), tie_chambers=tuple(tie_ch), tie_loops=tuple(loops),
                        contact_ref_m=cref,
                        node_layer=seg.astype(np.int64), tri_layer=chamber.copy())


def mesh_octahedron_sphere(radius_m: float, n_sub: int) -> MembraneMesh:
    """Closed polyhedron (subdivided octahedron projected to a sphere), outward normals.

    Used to check the enclosed-volume functional on closed meshes."""
    v = [np.array(p, float) for p in [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1),
                                       (0, 0, -1)]]
    f = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    verts = list(v)
    cache = {}

    def mid(a, b):
        key = (min(a, b), max(a, b))
        if key not in cache:
            p = verts[a] + verts[b]
            verts.append(p / np.linalg.norm(p))
            cache[key] = len(verts) - 1
        return cache[key]

    for _ in range(n_sub):
        nf = []
        for a, b, c in f:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    x = radius_m * np.asarray(verts)
    tris = np.asarray(f, dtype=np.int64)
    return MembraneMesh(x, x.copy(), tris, np.zeros(len(tris), np.int64),
                        np.zeros((len(x), 3), bool), np.tile([1.0, 0, 0], (len(tris), 1)),
                        radius_m / 2**n_sub)
