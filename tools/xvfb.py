"""A private Xvfb server for VTK, whose Debian 9.1 build renders through GLX only.

Debian's python3-vtk9 has neither EGL nor OSMesa offscreen support: even an
offscreen vtkRenderWindow needs an X display. Without one, start() launches
Xvfb (Debian package xvfb) on a free display number (-displayfd) and points
DISPLAY at it. By default the server runs with -terminate: it exits when
its last client disconnects, i.e. when VTK's window closes or this process
ends (killing it from atexit would pull the display from under VTK's
windows, which close later). A process that opens and closes many windows
(the tests) asks for a persistent server and calls stop() itself; it runs
with -noreset, since a window opened while the server was resetting after
its last client left once failed to connect.
"""

import os
import subprocess

SCREEN = "4096x4096x24"  # room for the largest framebuffer the tools accept


_server = None


def start(persistent=False):
    """Ensures DISPLAY names a usable X server; returns False if Xvfb is missing."""
    global _server
    if os.environ.get("DISPLAY"):
        return True
    read_fd, write_fd = os.pipe()
    try:
        server = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-screen", "0", SCREEN,
                                   "-nolisten", "tcp"] + (["-noreset"] if persistent else ["-terminate"]),
                                  pass_fds=(write_fd,),
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except FileNotFoundError:
        os.close(read_fd)
        os.close(write_fd)
        return False
    os.close(write_fd)
    with os.fdopen(read_fd) as f:
        number = f.readline().strip()  # written once the server accepts connections
    if not number:
        server.kill()
        return False
    os.environ["DISPLAY"] = ":" + number
    _server = server
    return True


def stop():
    """Ends the server start() launched (call once no VTK window is left)."""
    global _server
    if _server is not None:
        _server.terminate()
        _server.wait()
        _server = None
        del os.environ["DISPLAY"]
