#!/usr/bin/env python3
"""Writes the binary-encoding seeds of fuzz/corpus/ (bin_*.aam).

The text seeds are written by hand; binary AAM holds raw float32/int32
payloads, so these come from this script (run it again after changing it:
`python3 fuzz/make_binary_seeds.py`). Layout as in AAM.md, "What real files
show": every tag is text with LF line ends; the numbers of V_List, TV_List
and C_List are raw little-endian float32 right after the count line; a
triangle is b"I: " + 4 int32, each texture layer b"\\nTI: " + 3 int32.
"""
import os
import struct

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def floats(*values):
    return struct.pack("<%df" % len(values), *values)


def tri(a, b, c, smoothing, *tex):
    out = b"I: " + struct.pack("<4I", a, b, c, smoothing & 0xFFFFFFFF)
    for t in tex:
        out += b"\nTI: " + struct.pack("<3I", *t)
    return out


MATERIALS_TEXTURED = (
    b"MATERIALS\nMatCount: 1\nMat# 0\n{\n\tName: metal\n\tClass: Standard\n"
    b"\tAm:  0.0  0.0  0.0\n\tDi:  0.7  0.0  0.0\n\tSp:  1.0  1.0  1.0\n\tTr:  0.0\n\tSh:  0.3\n"
    b"\tTx: Y\n\t{\n\t\tFN: METAL.JPG\n\t\tFi: PYRAMIDAL\n\t\tIn:  1.0\n\t\tUT:  1.0\n\t\tVT:  1.0\n\t}\n"
    b"\tTS: Y\n\t{\n\t\tFN: light.png\n\t\tCh: 5\n\t}\n}\nENDMATERIALS\n"
)

# Coordinates whose bytes are b"\r\n ?" and b"I: ?": payloads may hold line
# ends and tag-like bytes, which the reader must not take for structure.
CRLF_FLOAT = struct.unpack("<f", b"\r\n ?")[0]
TAG_FLOAT = struct.unpack("<f", b"I: ?")[0]
QUAD = floats(-1, -1, 0, 1, -1, CRLF_FLOAT, -1, 1, TAG_FLOAT, 1, 1, -0.0)
QUAD_UV = floats(0, 0, 1, 0, 0, 1, 1, 1)


def mesh_two_layers():
    # Two TI: records per triangle, and an exporter-style tab before each tag
    # that follows a payload.
    body = (
        b"BINARY\nAAM_MESH\n" + MATERIALS_TEXTURED + b"GEOMETRY SmGEnabled\nNObj: 1\nNFrames: 1\n"
        b"Animation_mode: None\nFrame: 0\n{\n\tObj: 0 Plane01\n\tPar: -1\n\t{\n\tMatID: 0\n"
        b"\tUserProp: (null)\n\tV_List: 4\n" + QUAD + b"\tTV_List: 4\n" + QUAD_UV +
        b"\tI_List: 2 1\n\t\tNEWGROUP: 0\n" +
        tri(0, 1, 2, 1, (0, 1, 2), (2, 1, 0)) + tri(2, 1, 3, 0xFFFFFFFF, (2, 1, 3), (3, 1, 2)) +
        b"\t\tENDGROUP\n\t}\n}\nENDGEOMETRY\n")
    return body


def mesh_plain():
    # No header line, no textures, CR LF after a count (the reader accepts it),
    # two objects with several groups and no TI: records.
    verts = floats(0, 0, 0, 1, 0, 0, 0, 1, 0, float.fromhex("0x1.fffffep+127"), 1e-45, -2.5)
    body = (
        b"BINARY\nMATERIALS\nMatCount: 0\nENDMATERIALS\nGEOMETRY\nNObj: 2\nNFrames: 1\n"
        b"Animation_mode: None\nFrame: 0\n{\n\tObj: 0 a\n\tPar: -1\n\t{\n\tMatID: -1\n"
        b"\tV_List: 4\r\n" + verts + b"\tSKIN: N\n\tTV_List: 0\n\tI_List: 3 2\n\t\tNEWGROUP: 0\n" +
        tri(0, 1, 2, 0) + tri(1, 2, 3, 4) + b"\t\tENDGROUP\n\t\tNEWGROUP: 7\n" + tri(3, 2, 1, 8) +
        b"ENDGROUP\n\t}\n\n\tObj: 1 empty\n\tPar: 0\n\t{\n\tMatID: -1\n\tV_List: 0\n\tTV_List: 0\n"
        b"\tI_List: 0 0\n\t}\n}\nENDGEOMETRY\n")
    return body


def multiframe():
    tri_verts = lambda s: floats(0, 0, s, 1, 0, s, 0, 1, s)
    body = (b"BINARY\nAAM_MESH_MULTIFRAME\nMATERIALS\nMatCount: 0\nENDMATERIALS\nGEOMETRY SmGEnabled\n"
            b"NObj: 1\nNFrames: 2\nAnimation_mode: Full\nFrame: 0\n{\n\tObj: 0 wave\n\tPar: -1\n\t{\n"
            b"\tMatID: -1\n\tV_List: 3\n" + tri_verts(0) + b"\tC_List: 3\n" + floats(1, 0, 0, 0, 1, 0, 0, 0, 1) +
            b"\tTV_List: 3\n" + floats(0, 0, 1, 0, 0, 1) + b"\tI_List: 1 1\n\t\tNEWGROUP: 0\n" +
            tri(0, 1, 2, 1, (0, 1, 2)) + b"\t\tENDGROUP\n\t}\n}\nFrame: 1\n{\n\tObj: 0 wave\n\tPar: -1\n\t{\n"
            b"\tMatID: -1\n\tV_List: 3\n" + tri_verts(0.5) + b"\t}\n}\nENDGEOMETRY\n")
    return body


def character():
    # Tracks stay text in the binary encoding.
    body = (b"BINARY\nAAM_CHARACTER\nMATERIALS\nMatCount: 0\nENDMATERIALS\nGEOMETRY SmGEnabled\n"
            b"NObj: 1\nNFrames: 30\nAnimation_mode: Keyframe\nFrame: 0\n{\n\tObj: 0 Bip01\n\tPar: -1\n\t{\n"
            b"\tPiv: 0.0 0.0 0.0 0.0 0.0 0.0 1.0\n\tMir: 0\n"
            b"\tTM: 1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0 1.0 1.0\n"
            b"\tMatID: -1\n\tV_List: 3\n" + floats(0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\tTV_List: 0\n"
            b"\tI_List: 1 1\n\t\tNEWGROUP: 0\n" + tri(0, 1, 2, 1) + b"\t\tENDGROUP\n\tAnim_Ctrl: Y\n"
            b"\tPsSam: 2\n\t\t0 0.0 0.0 0.0\n\t\t29 1.0 0.0 0.0\n"
            b"\tRtBez: 1\n\t\t0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0\n\t}\n}\nENDGEOMETRY\n")
    return body


def truncated():
    # Cut inside a TI: record: the reader must name the end of file.
    whole = mesh_two_layers()
    return whole[: whole.find(b"\nTI: ") + 9]


def bad_index():
    whole = mesh_two_layers()
    return whole.replace(tri(2, 1, 3, 0xFFFFFFFF, (2, 1, 3), (3, 1, 2)),
                         tri(2, 1, 3, 0xFFFFFFFF, (2, 1, 3), (3, 1, 4)))


def nan_vertex():
    return mesh_two_layers().replace(QUAD, floats(-1, -1, 0, 1, -1, 0, -1, 1, 0, 1, 1, float("nan")))


SEEDS = {
    "bin_mesh_two_layers.aam": mesh_two_layers,
    "bin_plain_groups.aam": mesh_plain,
    "bin_multiframe_colors.aam": multiframe,
    "bin_character.aam": character,
    "broken_bin_truncated.aam": truncated,
    "broken_bin_index.aam": bad_index,
    "broken_bin_nan.aam": nan_vertex,
}

if __name__ == "__main__":
    for name, make in SEEDS.items():
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(make())
