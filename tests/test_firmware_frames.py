"The firmware's C frame code, compiled on the host, agrees byte for byte with the Python protocol."
import json, shutil, subprocess
from pathlib import Path
import pytest
from conftest import ROOT
from gift.glove_protocol import FrameDecoder, decode_ident, encode_command, frame_test_vectors, C_CUE, C_RATE, C_IDENTIFY

FW = ROOT / "firmware"
CC = shutil.which("gcc") or shutil.which("cc")
VECTORS = json.loads((FW / "test" / "vectors.json").read_text())

def test_vectors_file_matches_the_python_encoder():
    assert VECTORS == frame_test_vectors(), "regenerate firmware/test/vectors.json from gift.glove_protocol.frame_test_vectors()"

@pytest.fixture(scope="module")
def tool(tmp_path_factory):
    if not CC: pytest.fail("no C compiler (gcc) on this machine: install build-essential")
    exe = tmp_path_factory.mktemp("fw") / "frame_tool"
    subprocess.run([CC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-o", exe, FW / "test" / "frame_tool.c", FW / "gift_glove" / "gift_frame.c"], check=True)
    if shutil.which("g++"):   # the sketch is C++: the frame code must compile as C++ too
        subprocess.run(["g++", "-x", "c++", "-Wall", "-Wextra", "-Werror", "-fsyntax-only", FW / "gift_glove" / "gift_frame.c"], check=True)
    return lambda text: subprocess.run([exe], input=text, capture_output=True, text=True, check=True).stdout.split()

def test_c_encoder_reproduces_every_vector(tool):
    lines = []
    for v in VECTORS:
        if v["kind"] == "sample": lines.append(" ".join(map(str, ["sample", v["seq"], v["t_us"], *v["adc"], *v["imu"], v["flags"]])))
        elif v["kind"] == "ident": lines.append(" ".join(map(str, ["ident", v["glove_id"], *v["firmware"], v["rate_hz"]])))
        elif v["kind"] == "ack": lines.append(f"ack {v['command']} {v['status']}")
    want = [v["hex"] for v in VECTORS if v["kind"] in ("sample", "ident", "ack")]
    assert tool("\n".join(lines) + "\n") == want

def test_python_decoder_reads_c_frames(tool):
    hexes = tool("sample 9 123456 1 2 3 4 5 6 7 8 9 4095 -1 0 1 4\nident GIFT-R-007 2 1 0 250\n")
    s, o = FrameDecoder().feed(bytes.fromhex(hexes[0]) + bytes.fromhex(hexes[1]))
    assert s["seq"].tolist() == [9] and s["adc"][0].tolist() == [1, 2, 3, 4, 5, 6, 7, 8, 9, 4095] and s["imu"][0].tolist() == [-1, 0, 1]
    assert decode_ident(o[0][1]) == dict(glove_id="GIFT-R-007", firmware="2.1.0", protocol=1, rate_hz=250, adc_bits=12)

def test_c_command_parser_resyncs(tool):
    good = encode_command(C_CUE, 200) + encode_command(C_RATE, 500) + encode_command(C_IDENTIFY)
    bad = bytearray(encode_command(C_RATE, 100)); bad[6] ^= 0x40
    stream = b"\x00\xa5\xa5junk" + good[:10] + bytes(bad) + good[10:]
    out = tool(f"parse {stream.hex()}\n")
    assert out == [str(C_CUE), "200", str(C_RATE), "500", str(C_IDENTIFY), "0", "crc_errors", "1"]
