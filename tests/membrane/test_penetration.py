"""Self-penetration count against closed forms: a sphere alone, and two merged spheres."""

import numpy as np
import pytest

from seadeploy.physics.inflation.membrane.mesh import mesh_octahedron_sphere
from seadeploy.physics.inflation.membrane.penetration import penetrated_faces


def test_a_closed_sphere_has_no_penetrated_face():
    m = mesh_octahedron_sphere(0.01, 3)
    assert penetrated_faces(m.x0_m, m.triangles) == 0


@pytest.mark.parametrize("d", [0.5, 1.0, 1.5])
def test_two_overlapping_spheres_penetrate_by_their_cap_area(d):
    """Two unit spheres, centres d apart, as one surface: the part of each inside the other is a
    spherical cap of height 1 - d/2, i.e. (1 - d/2)/2 of its area (Archimedes). Faces of the
    fine octahedral sphere have nearly equal areas, so the penetrated share of faces matches."""
    m = mesh_octahedron_sphere(1.0, 4)
    x = np.vstack([m.x0_m, m.x0_m + [d, 0.0, 0.0]])
    tris = np.vstack([m.triangles, m.triangles + len(m.x0_m)])
    share = penetrated_faces(x, tris) / len(tris)
    assert share == pytest.approx((1.0 - d / 2.0) / 2.0, abs=0.02)


def test_apart_spheres_do_not_penetrate():
    m = mesh_octahedron_sphere(1.0, 2)
    x = np.vstack([m.x0_m, m.x0_m + [2.5, 0.0, 0.0]])
    tris = np.vstack([m.triangles, m.triangles + len(m.x0_m)])
    assert penetrated_faces(x, tris) == 0


def test_a_sheet_pushed_through_its_partner_is_counted():
    """A pillow whose top sheet is pushed, over a central square, below its bottom sheet: the
    region between the two is inside out (winding number -1), so both sheets' faces over the
    square are counted (a count of faces above 1/2 alone would see none), the faces of the steep
    rim of the square at most, and none elsewhere."""
    from seadeploy.physics.inflation.membrane.mesh import mesh_pillow

    n = 16
    m = mesh_pillow(1.0, n, bulge_m=0.05)
    x = m.x0_m.copy()
    tris = m.triangles
    n_top = len(tris) // 2
    top = np.unique(tris[:n_top])
    top = top[x[top, 2] > 0.0]  # the interior of the top sheet (the seam sits at z = 0)
    dip = top[(np.abs(x[top, 0]) < 0.26) & (np.abs(x[top, 1]) < 0.26)]
    x[dip, 2] = -2.0 * x[dip, 2] - 0.01  # below the bottom sheet (at minus the same bump)
    moved = np.isin(tris[:n_top], dip)
    inside = int(np.all(moved, axis=1).sum())
    rim = int(np.any(moved, axis=1).sum()) - inside
    assert inside == 2 * 8 * 8 and penetrated_faces(m.x0_m, tris) == 0  # 9 x 9 nodes moved
    count = penetrated_faces(x, tris)
    # each top face over the square and the bottom face beneath it; the rim's faces either way
    assert 2 * inside <= count <= 2 * (inside + rim)
