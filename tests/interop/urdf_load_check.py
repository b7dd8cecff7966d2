"""Loads URDF files with pybullet and MuJoCo and fails on any error or warning either
prints (both print from C, so standard output and error are captured at the file
descriptor level).

usage: urdf_load_check.py FILE.urdf...

Prints `ok FILE pybullet links=N mujoco bodies=M` per file, or the messages, and exits 1
when any file failed or printed a warning."""
import os
import sys
import tempfile


def captured(fn):
    """Runs fn() with fds 1 and 2 redirected to a file; returns (result, text)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as f:
        os.dup2(f.fileno(), 1)
        os.dup2(f.fileno(), 2)
        try:
            result, error = fn(), None
        except Exception as e:  # a loader's rejection
            result, error = None, e
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
        f.seek(0)
        text = f.read().decode(errors="replace")
    if error is not None:
        text += f"\n{type(error).__name__}: {error}"
    return result, text


def pybullet_load(path):
    import pybullet as p
    cid = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(path, useFixedBase=True, physicsClientId=cid)
        return p.getNumJoints(body, physicsClientId=cid) + 1
    finally:
        p.disconnect(cid)


def mujoco_load(path):
    import mujoco
    m = mujoco.MjModel.from_xml_path(path)
    return m.nbody


def main():
    import pybullet  # noqa: F401  (its build banner is printed once, on import)
    import mujoco  # noqa: F401
    bad = 0
    for path in sys.argv[1:]:
        msgs = []
        links, text = captured(lambda: pybullet_load(path))
        noise = [l for l in text.splitlines() if l.strip() and not l.startswith("pybullet build time")]
        if links is None or noise:
            msgs.append("pybullet: " + " | ".join(noise))
        bodies, text = captured(lambda: mujoco_load(path))
        noise = [l for l in text.splitlines() if l.strip()]
        if bodies is None or noise:
            msgs.append("mujoco: " + " | ".join(noise))
        if msgs:
            bad += 1
            print(f"FAIL {path}: " + "; ".join(msgs))
        else:
            print(f"ok {path} pybullet links={links} mujoco bodies={bodies}")
    print(f"{len(sys.argv) - 1 - bad} passed, {bad} failed")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
