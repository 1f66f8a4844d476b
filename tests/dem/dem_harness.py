"""What the DEM aggregate tests share: cocoa-dem on a .prm with --set
overrides, and the ok / FAIL lines (`ok` is False after any failure)."""
import os
import subprocess
import sys

BIN = os.environ["COCOA_BIN"]
ok = True


def check(cond, what):
    global ok
    print(("ok: " if cond else "FAIL: ") + what)
    ok &= bool(cond)


def command(prm, out, *sets):
    args = [os.path.join(BIN, "cocoa-dem"), prm, "--set", f"Output directory={out}"]
    for s in sets:
        args += ["--set", s]
    return args


def run(prm, out, *sets):
    """Run cocoa-dem to the end (stop the test if it fails); its stdout."""
    r = subprocess.run(command(prm, out, *sets), capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout[-3000:], r.stderr[-3000:])
        sys.exit(f"cocoa-dem failed for {out}")
    return r.stdout
