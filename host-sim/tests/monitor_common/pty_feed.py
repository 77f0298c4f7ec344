"""A serial port for the monitor's tests: a pseudo-terminal in raw mode. Prints the device
path, writes the capture FILE to it after DELAY seconds, holds it open for 3 s, then closes
it (the monitor sees the port go away). Usage: pty_feed.py FILE [DELAY]"""
import os
import pty
import sys
import time
import tty

master, slave = pty.openpty()
tty.setraw(slave)  # bytes pass untouched: no CR/LF translation, no echo
print(os.ttyname(slave), flush=True)
data = open(sys.argv[1], "rb").read()
time.sleep(float(sys.argv[2]) if len(sys.argv) > 2 else 1.0)
os.write(master, data)
time.sleep(3)
