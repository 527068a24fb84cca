#!/usr/bin/env python3
"""Writes the binary seeds of tests/fuzz/corpus/ (the text seeds are plain files there):
FMU archives, a .glb and raw TCP frames. Run from anywhere; the outputs are committed."""
import base64, json, os, struct, tempfile, zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CORPUS = os.path.join(HERE, "corpus")


def out(harness, name, data):
    os.makedirs(os.path.join(CORPUS, harness), exist_ok=True)
    with open(os.path.join(CORPUS, harness, name), "wb") as f:
        f.write(data)


def fmu(name, description, identifier):
    path = os.path.join(tempfile.mkdtemp(), name)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(description, "modelDescription.xml")
        # Opening an archive never loads the binary: a few bytes stand in for it.
        z.writestr(f"binaries/linux64/{identifier}.so", b"\x7fELF not loaded")
        z.writestr("resources/greeting.txt", b"hello\n")
    with open(path, "rb") as f:
        out("fmu_archive", name, f.read())


def glb(gltf_text):
    doc = json.loads(gltf_text)
    uri = doc["buffers"][0].pop("uri")
    payload = base64.b64decode(uri.split(",", 1)[1])
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    payload += b"\0" * (-len(payload) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(payload), 0x004E4942) + payload
    return b"glTF" + struct.pack("<II", 2, 12 + len(body)) + body


def tcp_raw_frames():
    # Header byte 0: type (0 double, 1 single, 2 int32, 3 uint8) | big-endian << 2 | value type << 3
    # | ranged << 5; byte 1: elements - 1.
    out("tcp_raw_frames", "double-le-3", bytes([0, 2]) + struct.pack("<3d", 1, 12.5, 70) * 2)
    out("tcp_raw_frames", "double-be-4-seq", bytes([4, 3]) + struct.pack(">4d", 1, 0, 3, 12) + struct.pack(">4d", 1, 1, 3, 13))
    out("tcp_raw_frames", "single-le-2", bytes([1 | 1 << 5, 1]) + struct.pack("<2f", 3.5, 99))
    out("tcp_raw_frames", "int32-be-3", bytes([2 | 4 | 2 << 3, 2]) + struct.pack(">3i", 1, -5, 70))
    out("tcp_raw_frames", "uint8-8-boolean", bytes([3 | 3 << 3, 7]) + bytes([0, 1, 1, 0, 1, 0, 0, 1]))


def main():
    models = os.path.join(ROOT, "runtime", "behavior", "models")
    fmu("hot_mixer.fmu", os.path.join(models, "hot_mixer", "modelDescription.xml"), "hot_mixer")
    fmu("faulty.fmu", os.path.join(ROOT, "tests", "fmus", "faulty.xml"), "faulty")
    with open(os.path.join(CORPUS, "gltf", "triangle.gltf")) as f:
        out("gltf", "triangle.glb", glb(f.read()))
    tcp_raw_frames()


if __name__ == "__main__":
    main()
