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
