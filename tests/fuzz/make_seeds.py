#!/usr/bin/env python3
"""Writes the binary seeds of tests/fuzz/corpus/ (the text seeds are plain files there):
FMU archives, a .glb, camera frames and raw TCP frames. Run from anywhere (the JPEG frames compile a small OpenCV
program with c++ and pkg-config); the outputs are committed."""
import base64, json, os, struct, subprocess, tempfile, zipfile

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


def camera_frames():
    # Header: flags (bit 0: MJPEG), width - 1, height - 1, stride padding; then the buffer.
    w, h = 8, 4
    yuyv = bytes((16 + 7 * i) % 256 for i in range(w * 2 * h))
    out("camera_frames", "yuyv-8x4", bytes([0, w - 1, h - 1, 0]) + yuyv)
    out("camera_frames", "yuyv-8x4-padded", bytes([0, w - 1, h - 1, 4]) + b"".join(
        yuyv[r * w * 2:(r + 1) * w * 2] + b"\0" * 4 for r in range(h)))
    for q, jpg in jpegs(16, 8, (50, 95)).items():
        out("camera_frames", f"mjpeg-16x8-q{q}", bytes([1, 15, 7, 0]) + jpg)


# OpenCV's own encoder (the decoder's counterpart), through a throwaway C++ program.
JPEG_SOURCE = r"""
#include <opencv2/imgcodecs.hpp>
#include <cstdio>
#include <cstdlib>
int main(int argc, char** argv) {
  cv::Mat img(std::atoi(argv[2]), std::atoi(argv[1]), CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 16, y * 32, 128);
  std::vector<uchar> buf;
  cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, std::atoi(argv[3])});
  fwrite(buf.data(), 1, buf.size(), stdout);
}
"""


def jpegs(w, h, qualities):
    tmp = tempfile.mkdtemp()
    src, exe = os.path.join(tmp, "jpeg.cpp"), os.path.join(tmp, "jpeg")
    with open(src, "w") as f:
        f.write(JPEG_SOURCE)
    flags = subprocess.run(["pkg-config", "--cflags", "--libs", "opencv4"], check=True, capture_output=True,
                           text=True).stdout.split()
    subprocess.run(["c++", src, "-o", exe] + flags, check=True)
    return {q: subprocess.run([exe, str(w), str(h), str(q)], check=True, capture_output=True).stdout
            for q in qualities}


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
    camera_frames()
    tcp_raw_frames()


if __name__ == "__main__":
    main()
