#!/usr/bin/env python3
"""The error of another tool's animation in skelconv's metric
(docs/compression.md): ACL's virtual vertices, model space, the largest over
every sample and joint, as a multiple of the default tolerance
(5.6e-5 x the skeleton's height, shell height / 60).

Usage: bench/gltf_anim_error.py REFERENCE.pack OTHER.glb
  REFERENCE.pack  the same source baked with `skelconv --lossless` (float
                  tracks; the reference the codec is measured against)
  OTHER.glb       a glTF binary whose nodes carry the joints' names, with
                  uncompressed buffers (bench/gltf_unmeshopt decodes
                  gltfpack -c / -cc output first)
Prints, per clip (in order, paired with the glTF's animations in order),
the largest and the 99th-percentile error. Needs numpy and zstandard
(Debian: python3-numpy, python3-zstandard)."""
import json
import struct
import sys

import numpy as np
import zstandard


# ---- the reference pack (float tracks only) --------------------------------
def load_pack(path):
    d = open(path, "rb").read()
    nsec = struct.unpack_from("<I", d, 12)[0]
    secs = {}
    for i in range(nsec):
        t, enc, off, st, raw, _ck, _items, _aux, _res = struct.unpack_from("<IIQQQIIII", d, 32 + 48 * i)
        b = d[off:off + st]
        if enc == 2:
            b = zstandard.ZstdDecompressor().decompress(b, max_output_size=raw)
        secs[struct.pack("<I", t).decode()] = b
    strs = secs["STRS"]

    def s(o):
        return strs[o:strs.index(b"\0", o)].decode("utf-8", "replace")

    sk = secs["SKEL"]
    cnt, rs, _ac, _ars = struct.unpack_from("<IIII", sk, 0)
    joints = []
    for i in range(cnt):
        f = struct.unpack_from("<Ii3f4f3f", sk, 16 + rs * i)
        joints.append(dict(name=s(f[0]), parent=f[1], t=np.array(f[2:5]), r=np.array(f[5:9]),
                           s=np.array(f[9:12])))
    clips = []
    c = secs.get("CLIP")
    if c:
        cnt, rs, ac, ars = struct.unpack_from("<IIII", c, 0)
        trk = [struct.unpack_from("<HBBI", c, 16 + rs * cnt + ars * i) for i in range(ac)]
        for i in range(cnt):
            name, dur, rate, fc, ft, tc, root, fl = struct.unpack_from("<IffIIIII", c, 16 + rs * i)
            tracks = []
            for (j, k, e, data) in trk[ft:ft + tc]:
                if e not in (1, 2):
                    sys.exit("%s: clip %s has quantized tracks; bake it with --lossless" % (path, s(name)))
                comps = 4 if k == 2 else 3
                n = fc if e == 2 else 1
                v = np.frombuffer(c, dtype="<f4", count=n * comps, offset=data).reshape(n, comps)
                tracks.append((j, k, np.repeat(v, fc, axis=0) if n == 1 else v.astype(float)))
            clips.append(dict(name=s(name), rate=rate, frames=fc, tracks=tracks))
    return joints, clips


def qmat(q):
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - z * w)
    R[..., 0, 2] = 2 * (x * z + y * w)
    R[..., 1, 0] = 2 * (x * y + z * w)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - x * w)
    R[..., 2, 0] = 2 * (x * z - y * w)
    R[..., 2, 1] = 2 * (y * z + x * w)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def pack_model(joints, clip):
    F, J = clip["frames"], len(joints)
    T = np.tile([j["t"] for j in joints], (F, 1, 1)).astype(float)
    R = np.tile([j["r"] for j in joints], (F, 1, 1)).astype(float)
    S = np.tile([j["s"] for j in joints], (F, 1, 1)).astype(float)
    for (j, k, v) in clip["tracks"]:
        {1: T, 2: R, 3: S}[k][:, j] = v
    R /= np.linalg.norm(R, axis=-1, keepdims=True)
    A = np.empty((F, J, 3, 3))
    P = np.empty((F, J, 3))
    L = qmat(R) * S[:, :, None, :]
    for j, jt in enumerate(joints):
        p = jt["parent"]
        if p < 0:
            A[:, j], P[:, j] = L[:, j], T[:, j]
        else:
            A[:, j] = A[:, p] @ L[:, j]
            P[:, j] = np.einsum("fab,fb->fa", A[:, p], T[:, j]) + P[:, p]
    return A, P


def height(joints):
    A, P = pack_model(joints, dict(frames=1, tracks=[]))
    e = P[0].max(0) - P[0].min(0)
    return e.max() if e.max() > 0 else 1.0


# ---- the glTF --------------------------------------------------------------
CT = {5126: ("<f4", 4), 5122: ("<i2", 2), 5123: ("<u2", 2), 5120: ("<i1", 1), 5121: ("<u1", 1)}
NORM = {5122: 32767.0, 5120: 127.0, 5123: 65535.0, 5121: 255.0}
NC = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}


def load_glb(path):
    d = open(path, "rb").read()
    off, js, binc = 12, None, None
    while off < len(d):
        ln, t = struct.unpack_from("<II", d, off)
        if t == 0x4E4F534A:
            js = json.loads(d[off + 8:off + 8 + ln])
        elif t == 0x004E4942:
            binc = d[off + 8:off + 8 + ln]
        off += 8 + ln
    return js, binc


def accessor(js, b, i):
    a = js["accessors"][i]
    bv = js["bufferViews"][a["bufferView"]]
    if "extensions" in bv:
        sys.exit("compressed buffer views: decode them with bench/gltf_unmeshopt first")
    dt, sz = CT[a["componentType"]]
    n = NC[a["type"]]
    stride = bv.get("byteStride", sz * n)
    off = bv.get("byteOffset", 0) + a.get("byteOffset", 0)
    out = np.array([np.frombuffer(b, dtype=dt, count=n, offset=off + k * stride)
                    for k in range(a["count"])], dtype=float)
    if a.get("normalized"):
        out = np.maximum(out / NORM[a["componentType"]], -1.0)
    return out


def slerp(a, b, t):
    d = np.dot(a, b)
    if d < 0:
        b, d = -b, -d
    if d > 0.9995:
        r = a + (b - a) * t
        return r / np.linalg.norm(r)
    th = np.arccos(min(d, 1.0))
    return (np.sin((1 - t) * th) * a + np.sin(t * th) * b) / np.sin(th)


def glb_channels(js, b, anim):
    out = []
    for ch in anim["channels"]:
        s = anim["samplers"][ch["sampler"]]
        out.append((ch["target"]["node"], ch["target"]["path"], accessor(js, b, s["input"])[:, 0],
                    accessor(js, b, s["output"])))
    return out


def glb_model(js, channels, t, parents, order):
    nodes = js["nodes"]
    T = np.array([n.get("translation", [0, 0, 0]) for n in nodes], float)
    R = np.array([n.get("rotation", [0, 0, 0, 1]) for n in nodes], float)
    S = np.array([n.get("scale", [1, 1, 1]) for n in nodes], float)
    for node, path, ti, v in channels:
        if t <= ti[0]:
            k0 = k1 = 0
            u = 0.0
        elif t >= ti[-1]:
            k0 = k1 = len(ti) - 1
            u = 0.0
        else:
            k1 = int(np.searchsorted(ti, t))
            k0 = k1 - 1
            u = (t - ti[k0]) / (ti[k1] - ti[k0])
        if path == "rotation":
            val = slerp(v[k0] / np.linalg.norm(v[k0]), v[k1] / np.linalg.norm(v[k1]), u)
        else:
            val = v[k0] * (1 - u) + v[k1] * u
        {"translation": T, "rotation": R, "scale": S}[path][node] = val
    M = [None] * len(nodes)
    for i in order:
        L = np.eye(4)
        L[:3, :3] = qmat(R[i]) * S[i][None, :]
        L[:3, 3] = T[i]
        M[i] = L if parents[i] < 0 else M[parents[i]] @ L
    return M


def main(pack_path, glb_path):
    joints, clips = load_pack(pack_path)
    H = height(joints)
    eps, shell = 5.6e-5 * H, H / 60.0
    js, b = load_glb(glb_path)
    parents = [-1] * len(js["nodes"])
    for i, n in enumerate(js["nodes"]):
        for c in n.get("children", []):
            parents[c] = i
    order, seen = [], set()

    def visit(i):
        if i not in seen:
            if parents[i] >= 0:
                visit(parents[i])
            seen.add(i)
            order.append(i)
    for i in range(len(js["nodes"])):
        visit(i)
    names = {n.get("name"): i for i, n in enumerate(js["nodes"])}
    anims = js.get("animations", [])
    for ci, clip in enumerate(clips):
        if ci >= len(anims):
            break
        channels = glb_channels(js, b, anims[ci])
        A, P = pack_model(joints, clip)
        errs = []
        for f in range(clip["frames"]):
            M = glb_model(js, channels, f / clip["rate"], parents, order)
            for j, jt in enumerate(joints):
                g = names.get(jt["name"])
                if g is None:
                    continue
                cn = np.linalg.norm(A[f, j], axis=0)
                d = (M[g][:3, :3] - A[f, j]) * (shell / cn)[None, :] + (M[g][:3, 3] - P[f, j])[:, None]
                errs.append(np.sqrt((d * d).sum(0)).max())
        errs = np.array(errs)
        print("%-20s max %8.2f x tolerance, p99 %8.2f" % (clip["name"], errs.max() / eps,
                                                          np.percentile(errs, 99) / eps))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
