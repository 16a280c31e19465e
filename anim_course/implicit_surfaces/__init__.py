"""Implicit surfaces (隐式曲面): field kernels, metaballs, convolution surfaces, CSG,
queries and polygonising (lecture 15, notebook ``08_implicit``).

A surface is the zero set of a function :math:`f(x, y, z)` defined over space: inside
:math:`f > 0`, outside :math:`f < 0`, on the surface :math:`f = 0`. For a metaball
system :math:`f(\\mathbf P) = F(\\mathbf P) - c` with the summed field :math:`F` and the
threshold :math:`c`.

Modules
-------
kernels      Wyvill's six-degree polynomial, Nishimura's metaball, Blinn, Gaussian
fields       metaball fields with compact support, gradients, grid sampling
convolution  convolution surfaces: skeleton ⊗ Gaussian kernel (segments in closed form)
csg          union, intersection, difference, blended union
queries      inside/outside/on, ray–surface intersection
polygonize   marching cubes (scikit-image) → vertices, faces, normals
widgets      the notebook's panels (the only module importing display libraries)

Importing this package loads numpy and scipy only.
"""

from .kernels import (KERNELS, blinn, blinn_derivative, gaussian, gaussian_derivative,
                      kernel_names, nishimura, nishimura_derivative, wyvill,
                      wyvill_derivative, wyvill_radius)
from .grid import Grid, make_grid
from .fields import (MetaballField, metaball_field, metaball_field_naive,
                     metaball_gradient, metaball_grid)
from .convolution import (ConvolutionField, convolution_field, point_skeleton_field,
                          polyline_segments, segment_field_quadrature,
                          segments_as_point_blobs, triangle_field)
from .csg import blended_union, complement, difference, intersection, union
from .polygonize import Mesh, mesh_components, polygonize, sample_field  # skimage: on use
from .queries import (INSIDE, ON, OUTSIDE, RayHits, classify, classify_points,
                      field_normals, ray_intersect, RaycastImage, raycast_image)

__all__ = [
    "KERNELS", "kernel_names",
    "wyvill", "wyvill_derivative", "wyvill_radius", "nishimura", "nishimura_derivative",
    "blinn", "blinn_derivative", "gaussian", "gaussian_derivative",
    "Grid", "make_grid",
    "MetaballField", "metaball_field", "metaball_field_naive", "metaball_gradient",
    "metaball_grid",
    "ConvolutionField", "convolution_field", "point_skeleton_field", "polyline_segments",
    "segment_field_quadrature", "segments_as_point_blobs", "triangle_field",
    "union", "intersection", "difference", "complement", "blended_union",
    "INSIDE", "OUTSIDE", "ON", "classify", "classify_points", "field_normals",
    "RayHits", "ray_intersect", "RaycastImage", "raycast_image",
    "Mesh", "polygonize", "sample_field", "mesh_components",
]
