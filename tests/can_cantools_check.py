"""Decodes the C++ codec's frames with cantools (an independent DBC reader)
and checks every signal, the counter and the CRC-8 SAE J1850 checksum.
Usage: can_cantools_check.py CRANE_DBC VECTORS_BINARY"""
import subprocess
import sys

import cantools


def crc8(data):
    crc = 0xFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def main():
    db = cantools.database.load_file(sys.argv[1])
    out = subprocess.run([sys.argv[2], "--vectors"], check=True, capture_output=True, text=True).stdout
    failures, checked = 0, 0
    for line in out.strip().splitlines():
        ident, data, *pairs = line.split()
        frame_id, payload = int(ident, 16), bytes.fromhex(data)
        message = db.get_message_by_frame_id(frame_id)
        decoded = message.decode(payload, decode_choices=False)
        if crc8(payload[:7] + bytes([(frame_id >> 8) & 0xFF])) != payload[7] or decoded["Checksum"] != payload[7]:
            print(f"checksum mismatch in {message.name}: {data}")
            failures += 1
        for pair in pairs:
            name, value = pair.split("=")
            signal = message.get_signal_by_name(name)
            if abs(decoded[name] - float(value)) > signal.scale / 2 + 1e-12:
                print(f"{message.name}.{name}: cantools reads {decoded[name]}, the C++ codec was given {value}")
                failures += 1
            checked += 1
    print(f"{checked} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
