"""Reduce a part to a triangle budget with pymeshlab's quadric edge collapse, keeping its texture coordinates."""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from datagen.assets.parts import Part
from datagen.assets.repair import WELD_DECIMALS, position_index


def decimate_part(part: Part, target_faces: int) -> Part:
    """The part with at most about `target_faces` triangles; unchanged if it already fits.

    pymeshlab works on welded positions with per-corner (wedge) UVs, so UV seams stay seams instead of cracks.
    Normals are left to be recomputed from the new faces.
    """
    if part.triangles <= target_faces:
        return part
    import pymeshlab

    pos = position_index(part.vertices)
    welded_v = np.zeros((pos.max() + 1, 3))
    welded_v[pos] = part.vertices
    welded_f = pos[part.faces].astype(np.int32)
    ms = pymeshlab.MeshSet()
    if part.uv is not None:
        # per-vertex UVs on the split mesh -> per-corner UVs, then weld positions (seams keep both UVs per corner)
        ms.add_mesh(pymeshlab.Mesh(vertex_matrix=part.vertices, face_matrix=part.faces.astype(np.int32),
                                   v_tex_coords_matrix=part.uv.astype(np.float64)))
        ms.compute_texcoord_transfer_vertex_to_wedge()
        ms.meshing_merge_close_vertices(threshold=pymeshlab.PureValue(10.0 ** -WELD_DECIMALS))
        ms.meshing_decimation_quadric_edge_collapse_with_texture(targetfacenum=int(target_faces), qualitythr=0.3,
                                                                 preserveboundary=True, preservenormal=True)
    else:
        colors = None
        if part.colors is not None:
            colors = np.zeros((len(welded_v), 4))
            colors[pos] = np.c_[part.colors, np.ones(len(part.colors))]
        mesh = (pymeshlab.Mesh(vertex_matrix=welded_v, face_matrix=welded_f, v_color_matrix=colors) if colors is not None
                else pymeshlab.Mesh(vertex_matrix=welded_v, face_matrix=welded_f))
        ms.add_mesh(mesh)
        ms.meshing_decimation_quadric_edge_collapse(targetfacenum=int(target_faces), qualitythr=0.3,
                                                    preserveboundary=True, preservenormal=True, planarquadric=True)
    out = ms.current_mesh()
    v, f = out.vertex_matrix(), out.face_matrix().astype(np.int64)
    if part.uv is None:
        colors = out.vertex_color_matrix()[:, :3] if part.colors is not None else None
        return replace(part, vertices=v, faces=f, normals=None, colors=colors)
    # split welded vertices again wherever their corners carry different UVs
    wedge = out.wedge_tex_coord_matrix().reshape(-1, 3, 2)
    corner_keys = np.c_[f.reshape(-1, 1), np.round(wedge.reshape(-1, 2), 7)]
    unique, inverse = np.unique(corner_keys, axis=0, return_inverse=True)
    return replace(part, vertices=v[unique[:, 0].astype(np.int64)], faces=inverse.reshape(-1, 3), normals=None,
                   uv=unique[:, 1:3], colors=None)
