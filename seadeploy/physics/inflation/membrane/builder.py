"""Builder: mesh + film spec -> frozen :class:`MembraneModel` of named arrays, and
the :class:`Topology` (tie state -> DOF map, control-volume groups, sparse pattern).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from seadeploy.payload.tube import FilmSpec
from seadeploy.physics.inflation.membrane.assembly import Pattern, build_pattern
from seadeploy.physics.inflation.membrane.energy import (
    LAW_NH,
    LAW_NH_TF,
    LAW_SVK,
    LAW_SVK_TF,
    element_rest_frames,
    svk_voigt_matrix,
)
from seadeploy.physics.inflation.membrane.mesh import MembraneMesh

__all__ = ["MembraneModel", "Topology", "build_model", "build_topology", "cap_fan", "law_code"]


@dataclass(frozen=True)
class MembraneModel:
    """Frozen arrays of one membrane structure (SI).

    ``Dminv``/``area``/``thick`` per triangle; ``law`` an energy-law code with
    isotropic ``E_Pa``, ``nu``, tension-field smoothing ``delta`` (strain) and the
    Voigt matrix ``D`` (law SVK); ``node_area_m2`` lumped rest area per node,
    ``film_mass_kg`` lumped film mass per node, ``film_volume_m3`` film material
    volume per node.
    """

    mesh: MembraneMesh
    Dminv: np.ndarray
    area: np.ndarray
    thick: np.ndarray
    law: int
    E_Pa: float
    nu: float
    delta: float
    D: np.ndarray
    node_area_m2: np.ndarray
    film_mass_kg: np.ndarray
    film_volume_m3: np.ndarray
    film_density_kgpm3: float
    burst_stress_Pa: float

    @property
    def triangles(self) -> np.ndarray:
        return self.mesh.triangles

    @property
    def n_nodes(self) -> int:
        return self.mesh.n_nodes


def law_code(film: FilmSpec, wrinkling: bool) -> int:
    """Energy law for a film: tension-field relaxed when ``wrinkling`` is on."""
    ortho = film.youngs_modulus_long_Pa is not None or film.youngs_modulus_wrap_Pa is not None
    if film.law == "svk":
        if wrinkling and ortho:
            raise ValueError(
                "tension-field (wrinkling) relaxation is implemented for isotropic films only; "
                "give youngs_modulus_Pa without long/wrap moduli, or drop the wrinkling effect")
        return LAW_SVK_TF if wrinkling else LAW_SVK
    if ortho:
        raise ValueError("the neo-Hookean law is isotropic: remove youngs_modulus_long/wrap_Pa")
    return LAW_NH_TF if wrinkling else LAW_NH


def build_model(mesh: MembraneMesh, film: FilmSpec, *, wrinkling: bool = True,
                smoothing_strain: float = 1.0e-6) -> MembraneModel:
    """Finalise a frozen model from a mesh and a film spec."""
    Dminv, area = element_rest_frames(mesh.rest_m, mesh.triangles, mesh.axis)
    m = len(mesh.triangles)
    thick = np.full(m, film.thickness_m)
    E = film.youngs_modulus_Pa
    el = film.youngs_modulus_long_Pa or E
    ew = film.youngs_modulus_wrap_Pa or E
    D = svk_voigt_matrix(el, ew, film.poisson_ratio)
    na = np.zeros(mesh.n_nodes)
    np.add.at(na, mesh.triangles.ravel(), np.repeat(area / 3.0, 3))
    fv = na * film.thickness_m
    return MembraneModel(mesh, Dminv, area, thick, law_code(film, wrinkling), E,
                         film.poisson_ratio, smoothing_strain, D, na, fv * film.density_kgpm3, fv,
                         film.density_kgpm3, film.burst_stress_Pa)


@dataclass
class Topology:
    """DOF map and control-volume groups for one tie state.

    ``node_dof`` node -> DOF node (tied pairs share one); ``held`` which ties hold;
    ``chamber_group`` chamber -> CV group; ``tri_group`` triangle -> group.
    ``vol_tris`` / ``vol_group`` the triangles that bound the control volumes: the mesh's,
    then (tie flow ``orifice``) the caps that close each released tie's opening, once per
    side with opposite orientation; ``orifices`` per released tie (group a, group b, rows
    of its cap in ``vol_tris`` facing out of a).
    """

    held: tuple[bool, ...]
    node_dof: np.ndarray
    fixed_dofnode: np.ndarray
    chamber_group: np.ndarray
    tri_group: np.ndarray
    n_groups: int
    pattern: Pattern
    vol_tris: np.ndarray = None
    vol_group: np.ndarray = None
    orifices: tuple = ()


def cap_fan(loop: np.ndarray) -> np.ndarray:
    """Triangles fanned from the loop's first node over the loop (its orientation)."""
    k = np.arange(1, len(loop) - 1)
    return np.c_[np.full(len(k), loop[0]), loop[k], loop[k + 1]].astype(np.int64)


def build_topology(model: MembraneModel, held: tuple[bool, ...], *, bordered: bool,
                   tie_flow: str = "merge") -> Topology:
    """DOF merging for held ties, control-volume groups, pattern.

    A released tie either merges its two chambers into one group (``merge``) or leaves them
    two groups joined by an orifice (``orifice``): the opening is closed, for each side's
    volume, by a cap fanned over the tie's loop (the two caps cancel in the sum, so the two
    volumes add up exactly to the merged one)."""
    mesh = model.mesh
    n = mesh.n_nodes
    parent = np.arange(n)
    for h, pairs in zip(held, mesh.ties):
        if h:
            parent[pairs[:, 1]] = pairs[:, 0]
    uniq, node_dof = np.unique(parent, return_inverse=True)
    fixed = np.zeros((len(uniq), 3), bool)
    np.logical_or.at(fixed, node_dof, mesh.fixed)
    nch = max(mesh.n_chambers, 1)
    cg = np.arange(nch)
    if tie_flow == "merge":
        for h, (a, b) in zip(held, mesh.tie_chambers):
            if not h:
                ga, gb = cg[a], cg[b]
                cg[cg == gb] = ga
    elif tie_flow != "orifice":
        raise ValueError(f"tie_flow must be 'orifice' or 'merge', not {tie_flow!r}")
    _, cg = np.unique(cg, return_inverse=True)
    ng = int(cg.max()) + 1
    tri_group = np.where(mesh.chamber >= 0, cg[np.maximum(mesh.chamber, 0)], -1).astype(np.int64)
    vt, vg, orifices = [mesh.triangles], [tri_group], []
    if tie_flow == "orifice":
        if len(mesh.tie_loops) != len(mesh.ties):
            raise ValueError("tie_flow 'orifice' needs the mesh's tie loops (mesh_bladder gives them)")
        m = len(mesh.triangles)
        for h, (a, b), loop in zip(held, mesh.tie_chambers, mesh.tie_loops):
            if h:
                continue
            cap = cap_fan(loop)
            rows = np.arange(m, m + len(cap))
            vt += [cap, cap[:, ::-1]]
            vg += [np.full(len(cap), cg[a]), np.full(len(cap), cg[b])]
            orifices.append((int(cg[a]), int(cg[b]), rows))
            m += 2 * len(cap)
    vol_tris = np.ascontiguousarray(np.concatenate(vt), np.int64)
    vol_group = np.ascontiguousarray(np.concatenate(vg), np.int64)
    pat = build_pattern(vol_tris, node_dof, fixed, vol_group, ng if bordered else 0,
                        border_pairs=[(ga, gb) for ga, gb, _ in orifices] if bordered else ())
    return Topology(tuple(held), node_dof, fixed, cg.astype(np.int64), tri_group, ng, pat,
                    vol_tris, vol_group, tuple(orifices))
