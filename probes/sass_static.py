"""What the CUDA kernels compile to for sm_90, read off without a GPU: registers, spilled
bytes and SASS instructions per kernel (ptxas, from the PTX numba-cuda writes), and with
nvdisasm the instructions in each loop of the pair kernels (a loop: a backward branch).

    PYTHONPATH=. python3 -m probes.sass_static [SCENE] [key=value ...]

ptxas must be on PATH; nvdisasm on PATH or named by $NVDISASM (PyPI's
nvidia-cuda-nvdisasm has one) adds the loop sizes. The figures are static: the card's
timings say what they cost."""
import argparse
import os
import re
import shutil
import struct
import subprocess
import tempfile

from studies.io.errors import InputError

KERNELS = ("k_density", "k_forces", "k_block_loop", "k_grid_loop", "k_batch_loop")
SASS_BYTES = 16  # one sm_90 instruction


def text_bytes(cubin, kernel):
    """Bytes of machine code of the kernel's own .text section in an ELF cubin (the
    helper routines it calls, such as FP64 division's slow path, have their own)."""
    shoff = struct.unpack_from("<Q", cubin, 0x28)[0]
    size, count, names = struct.unpack_from("<HHH", cubin, 0x3A)
    sections = [struct.unpack_from("<IIQQQQIIQQ", cubin, shoff + k * size) for k in range(count)]
    table = sections[names][4]

    def name(offset):
        return cubin[table + offset:cubin.index(b"\0", table + offset)].decode()

    return sum(s[5] for s in sections if name(s[0]).startswith(".text.") and kernel in name(s[0]))


def loops(sass, kernel):
    """(first, last, length, reciprocals) of each loop in the kernel's own code of an
    nvdisasm listing, by instruction number: a branch back to a label before it closes
    one (a branch to itself is not one: every kernel ends with that trap, after its
    EXIT; a loop whose body `continue`s to a second label shows once per back edge, the
    shorter being its body). reciprocals counts the FP64 ones (MUFU.RCP64H) in the loop:
    where each candidate takes a known number, it tells how many an unrolled loop does."""
    labels, body, inside = {}, [], False
    for line in sass.splitlines():
        section = re.match(r"\s*\.text\.(\S+):", line)
        if section:
            inside = kernel in section.group(1)
            continue
        label = re.match(r"\s*(\.L_x_\d+):", line)
        if label and inside:
            labels[label.group(1)] = len(body)
            continue
        op = re.search(r"/\*[0-9a-f]{4,}\*/\s+(.*?);", line)
        if op and inside:
            body.append(op.group(1))
    found = []
    for k, op in enumerate(body):
        target = re.search(r"BRA\s+(?:[^`]*`\()?(\.L_x_\d+)", op)
        first = labels.get(target.group(1), k) if target else k
        if first < k:
            found.append((first, k, k - first + 1, sum("MUFU.RCP64H" in o for o in body[first:k + 1])))
    return found


def _assemble(ptx, workdir, name):
    """ptxas -O3 for sm_90; a PTX version newer than this ptxas takes is lowered to its
    own (numba-cuda's NVVM may be newer than the toolkit's assembler)."""
    src, out = os.path.join(workdir, f"{name}.ptx"), os.path.join(workdir, f"{name}.cubin")
    for _ in range(2):
        with open(src, "w") as f:
            f.write(ptx)
        run = subprocess.run(["ptxas", "-arch=sm_90", "-O3", "-c", "-v", "-o", out, src],
                             capture_output=True, text=True)
        newest = re.search(r"current version is '(\d+\.\d+)'", run.stderr)
        if run.returncode == 0 or not newest:
            break
        ptx = re.sub(r"^\.version \S+", f".version {newest.group(1)}", ptx, count=1, flags=re.M)
    if run.returncode != 0:
        raise RuntimeError(f"ptxas failed on {name}: {run.stderr.strip()[-400:]}")
    info = {key: int(m.group(1)) if (m := re.search(pattern, run.stderr)) else 0 for key, pattern in (
        ("registers", r"Used (\d+) registers"), ("stack", r"(\d+) bytes stack frame"),
        ("spill_stores", r"(\d+) bytes spill stores"), ("spill_loads", r"(\d+) bytes spill loads"))}
    with open(out, "rb") as f:
        info["instructions"] = text_bytes(f.read(), name) // SASS_BYTES
    return info, out


def report(scene_name="sod-seed", overrides=None):
    """{kernel: registers, stack, spills, instructions, and with nvdisasm `loops`}."""
    if shutil.which("ptxas") is None:
        raise InputError("ptxas: not on PATH (it comes with the CUDA toolkit)")
    from probes import ptx_ops
    nvdisasm = os.environ.get("NVDISASM") or shutil.which("nvdisasm")
    out = {}
    with tempfile.TemporaryDirectory() as workdir:
        for name, ptx in ptx_ops.scene_ptx(scene_name, overrides, KERNELS).items():
            info, cubin = _assemble(ptx, workdir, name)
            if nvdisasm and name in ("k_density", "k_forces"):
                sass = subprocess.run([nvdisasm, "-c", cubin], capture_output=True, text=True, check=True).stdout
                info["loops"] = [(n, rcp) for _, _, n, rcp in loops(sass, name)]
            out[name] = info
    return out


def main(argv):
    from studies.scenes import parse_set
    parser = argparse.ArgumentParser(prog="python -m probes.sass_static", description=__doc__.split("\n\n")[0])
    parser.add_argument("scene", nargs="?", default="sod-seed", help="a scene of the catalogue (default sod-seed)")
    parser.add_argument("overrides", nargs="*", metavar="key=value", help="scene fields to change")
    args = parser.parse_args(argv)
    if "=" in args.scene:  # only overrides were given: they apply to the default scene
        args.overrides.insert(0, args.scene)
        args.scene = "sod-seed"
    name = args.scene
    result = report(name, parse_set(args.overrides) if args.overrides else None)
    print(f"{name}: sm_90, ptxas -O3 (static counts; SASS instructions of each kernel's own code)")
    print(f"{'kernel':14s} {'regs':>5s} {'stack B':>8s} {'spill st':>9s} {'spill ld':>9s} {'instr':>6s}  "
          "loops: instructions/FP64 reciprocals")
    for kernel, r in result.items():
        sizes = " ".join(f"{n}/{rcp}" for n, rcp in r.get("loops", [])) or "-"
        print(f"{kernel:14s} {r['registers']:5d} {r['stack']:8d} {r['spill_stores']:9d} {r['spill_loads']:9d} "
              f"{r['instructions']:6d}  {sizes}")


if __name__ == "__main__":
    from studies.io.errors import script
    script(main)
