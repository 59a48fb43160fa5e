#!/usr/bin/env python3
"""Static worst-case stack depth of a linked Cortex-M (Thumb-2) ELF.

Used by the CTest firmware (tests/firmware/check.cmake, docs/firmware.md):

    stack_depth.py --objdump arm-none-eabi-objdump --elf image.elf \
                   --label "M4F image, pipeline" [--su file.su ...]

It reads `objdump -d <elf>` and, for every function reachable from the root
(`reset_handler`, the image's only entry), follows the function's control flow
instruction by instruction, tracking how many bytes the function has put on
the stack (push, vpush, stmdb/vstmdb sp!, sub sp, str [sp, #-N]! and their
inverses). That gives

  * the function's frame: the largest depth it reaches (what GCC's
    -fstack-usage reports for a "static" function), and
  * the depth at each of its calls: `bl`, and `b`/`b.w` to another function's
    symbol (a tail call: the callee's frame starts at the depth the caller
    has left, usually 0).

The worst stack of a function is max(frame, depth at a call + worst stack of
the callee); the call graph must be a DAG. Following paths (rather than
adding up the prologue) handles shrink-wrapped functions such as newlib's
sinf, whose push comes after an early return.

The analysis fails loudly (exit status 1, naming the function and the
instruction) rather than under-report when it meets anything it cannot bound:
recursion, an indirect call or jump (blx rN, bx rN other than lr, tbb/tbh,
a load or move into pc), a write to sp it does not understand, a branch into
the middle of another function, a path that pops more than it pushed or
returns with bytes still on the stack, or code that falls off the end of a
function. So a printed figure covers every function reachable from the root.

Not counted: exception entry (an interrupt would add its hardware frame, 32 B,
or 104 B with the FPU context, plus its handler's own stack); the images
have no interrupt handlers.

With --su, the frame found here for every function named in GCC's
-fstack-usage files that is in the image is compared with GCC's figure; a
difference (or a non-"static" entry) fails the run. This guards the parser:
GCC's figure is the same quantity, the function's own frame, computed by the
compiler.
"""

import argparse
import re
import subprocess
import sys


class AnalysisError(Exception):
    """Something the analysis cannot bound; the message names it."""


# ARM condition codes (al: always). "hs"/"lo" are objdump's names for cs/cc.
CONDITIONS = "eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al"
BRANCH = re.compile(r"^b(" + CONDITIONS + r")?$")  # b, beq, bls, ... (not bl, bx)
IT = re.compile(r"^it[te]{0,3}$")  # it, itt, ite, itete, ...
HEADER = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
# " 8000008:\tb57f      \tpush\t{r0, r1, lr}" (objdump -d, ARM; "@ ..." comments)
INSTRUCTION = re.compile(r"^\s*([0-9a-f]+):\t([0-9a-f ]+?)\s*\t(\S+)(?:\t(.*))?$")
TARGET = re.compile(r"^([0-9a-f]+) <([^>+]+)(\+0x[0-9a-f]+)?>$")
REGISTER_LIST = re.compile(r"\{([^}]*)\}")
IMMEDIATE = re.compile(r"^#(\d+)")
# Registers whose bytes a list holds: r0-r15 and their aliases 4 B, s 4 B, d 8 B.
CORE_REGISTERS = {"sb", "sl", "fp", "ip", "sp", "lr", "pc"}
MAX_DEPTHS_PER_INSTRUCTION = 16  # more distinct depths at one address: sp grows in a loop


class Instruction:
    def __init__(self, address, size, mnemonic, operands):
        self.address = address
        self.size = size  # bytes: 2 or 4 (Thumb-2)
        self.mnemonic = mnemonic  # as printed: "ldmia.w", "popeq", "vmov.f32"
        self.operands = operands  # without the "@ ..." comment


class Function:
    def __init__(self, name, start):
        self.name = name
        self.start = start
        self.instructions = []  # code only; literal pools (.word, .short) are left out
        self.index = {}  # address -> position in instructions
        self.frame = None  # bytes, from analyse()
        self.calls = []  # (depth at the call, callee name, address of the call)


def parse_objdump(text):
    """Functions (by name) and the start address of every symbol, from objdump -d."""
    functions = {}
    current = None
    for line in text.splitlines():
        header = HEADER.match(line)
        if header:
            current = Function(header.group(2), int(header.group(1), 16))
            functions[current.name] = current
            continue
        m = INSTRUCTION.match(line)
        if not m or current is None:
            continue
        mnemonic = m.group(3)
        if mnemonic.startswith("."):  # .word / .short / .byte: data (mapping symbol $d)
            continue
        operands = re.sub(r"\s*@.*$", "", m.group(4) or "").strip()
        address = int(m.group(1), 16)
        current.index[address] = len(current.instructions)
        size = len(m.group(2).replace(" ", "")) // 2
        current.instructions.append(Instruction(address, size, mnemonic, operands))
    return functions


def register_bytes(operands, where):
    """Bytes of the register list "{r4, r5, lr}" or "{d8-d15}" / "{s16-s31}"."""
    m = REGISTER_LIST.search(operands)
    if not m:
        raise AnalysisError(f"{where}: no register list in '{operands}'")
    total = 0
    for item in (x.strip() for x in m.group(1).split(",")):
        bounds = item.split("-")
        kind = bounds[0].rstrip("0123456789")
        width = 8 if kind == "d" else 4
        if kind not in ("r", "s", "d") and bounds[0] not in CORE_REGISTERS:
            raise AnalysisError(f"{where}: register '{item}' not understood")
        if len(bounds) == 1:
            count = 1
        else:  # a range: same kind at both ends
            if bounds[1].rstrip("0123456789") != kind:
                raise AnalysisError(f"{where}: register range '{item}' not understood")
            count = int(bounds[1][len(kind):]) - int(bounds[0][len(kind):]) + 1
        total += width * count
    return total


def list_has_pc(operands):
    m = REGISTER_LIST.search(operands)
    return bool(m) and "pc" in (x.strip() for x in m.group(1).split(","))


def immediate(text, where):
    m = IMMEDIATE.match(text.strip())
    if not m:
        raise AnalysisError(f"{where}: stack adjustment '{text}' is not an immediate")
    return int(m.group(1))


def stack_effect(base, operands, where):
    """(bytes pushed, negative if popped; True if the instruction returns).

    base is the mnemonic without .w/.n and without an IT condition. Raises on a
    write to sp or pc that is not one of the understood forms."""
    ops = [x.strip() for x in operands.split(",")]
    first = ops[0] if ops else ""
    if base == "push":
        return register_bytes(operands, where), False
    if base == "pop":
        return -register_bytes(operands, where), list_has_pc(operands)
    if base == "vpush":
        return register_bytes(operands, where), False
    if base == "vpop":
        return -register_bytes(operands, where), False
    if first == "sp!":  # store/load multiple with writeback to sp
        if base in ("stmdb", "stmfd", "vstmdb"):
            return register_bytes(operands, where), False
        if base in ("ldmia", "ldm", "ldmfd", "vldmia"):
            return -register_bytes(operands, where), list_has_pc(operands)
        raise AnalysisError(f"{where}: '{base} {operands}' writes sp in a way not understood")
    if first == "sp" and base in ("sub", "subw", "add", "addw"):
        # "sub sp, #N" (16-bit) or "sub sp, sp, #N" (sub.w / subw)
        if len(ops) == 2:
            amount = immediate(ops[1], where)
        elif len(ops) == 3 and ops[1] == "sp":
            amount = immediate(ops[2], where)
        else:
            raise AnalysisError(f"{where}: '{base} {operands}' sets sp from another register")
        return (amount if base.startswith("sub") else -amount), False
    if first == "sp" and base not in ("cmp", "cmn", "tst", "teq"):
        raise AnalysisError(f"{where}: '{base} {operands}' writes sp in a way not understood")
    # Single-register forms: "str.w r4, [sp, #-4]!" (a push), "ldr.w pc, [sp], #4" (a pop).
    pre = re.search(r"\[sp, #-(\d+)\]!$", operands)
    if pre and base.startswith("str"):
        return int(pre.group(1)), False
    post = re.search(r"\[sp\], #(\d+)$", operands)
    if post and base.startswith("ldr"):
        return -int(post.group(1)), first == "pc"
    if "[sp" in operands and ("!" in operands or re.search(r"\[sp\], ", operands)):
        raise AnalysisError(f"{where}: '{base} {operands}' writes sp in a way not understood")
    # Any other write to pc is an indirect jump (ldr pc, mov pc, add pc, ldm {.., pc}).
    if first == "pc" or (base.startswith("ldm") and list_has_pc(operands)):
        raise AnalysisError(f"{where}: indirect jump '{base} {operands}'")
    return 0, False


def branch_target(operands, where):
    """(address, symbol) of "8000010 <reset_handler+0x8>"; raises on a register."""
    m = TARGET.match(operands.split(",")[-1].strip())
    if not m:
        raise AnalysisError(f"{where}: indirect branch or call to '{operands}'")
    return int(m.group(1), 16), m.group(2)


def analyse(function, functions):
    """Sets function.frame and function.calls by walking every path with its depth."""
    if not function.instructions:
        raise AnalysisError(f"{function.name}: no instructions (data reached as code?)")
    seen = {}  # position -> set of depths already walked from there
    work = [(0, 0, 0)]  # (position, depth in bytes, IT instructions still to come)
    frame = 0
    calls = set()
    while work:
        pos, depth, it_left = work.pop()
        if pos >= len(function.instructions):
            raise AnalysisError(f"{function.name}: a path runs off the end of the function")
        depths = seen.setdefault((pos, it_left), set())
        if depth in depths:
            continue
        depths.add(depth)
        if len(depths) > MAX_DEPTHS_PER_INSTRUCTION:
            raise AnalysisError(f"{function.name}: sp changes without bound in a loop")
        ins = function.instructions[pos]
        where = f"{function.name} at {ins.address:x}"
        mnemonic = re.sub(r"\.[nw]$", "", ins.mnemonic)
        conditional = it_left > 0  # inside an IT block: may or may not execute
        base = mnemonic.split(".")[0]  # drop a data type (vmov.f32, vcvt.s32.f32)
        if conditional and base[-2:] in CONDITIONS.split("|") and len(base) > 2:
            base = base[:-2]  # popeq -> pop, bleq -> bl, vldrne -> vldr
        next_it = max(it_left - 1, 0)
        follow = []  # (position, depth) successors
        # The next instruction, if it directly follows this one (not after a literal pool).
        fallthrough = function.index.get(ins.address + ins.size)

        def fall(at_depth):
            if fallthrough is None:
                raise AnalysisError(f"{where}: falls off the end of the function or into data")
            follow.append((fallthrough, at_depth))

        if IT.match(base):
            follow.append((fallthrough, depth))
            next_it = len(base) - 1
        elif base in ("bl", "blx"):
            address, name = branch_target(ins.operands, where)
            if name not in functions or functions[name].start != address:
                raise AnalysisError(f"{where}: call into the middle of {name}")
            calls.add((depth, name, ins.address))
            if fallthrough is not None:
                follow.append((fallthrough, depth))
            # else: a call GCC put last, to a noreturn function (data or nothing follows it)
        elif BRANCH.match(base) or base in ("cbz", "cbnz"):
            if base in ("cbz", "cbnz"):
                is_conditional = True
            else:
                is_conditional = conditional or BRANCH.match(base).group(1) not in (None, "al")
            address, name = branch_target(ins.operands, where)
            if address in function.index:  # within this function
                follow.append((function.index[address], depth))
            elif name in functions and functions[name].start == address and name != function.name:
                calls.add((depth, name, ins.address))  # tail call at the current depth
            else:
                raise AnalysisError(f"{where}: branch to {address:x} <{name}> not understood")
            if is_conditional:
                fall(depth)
        elif base == "bx":
            if ins.operands != "lr":
                raise AnalysisError(f"{where}: indirect jump 'bx {ins.operands}'")
            if depth != 0:
                raise AnalysisError(f"{where}: returns with {depth} B still on the stack")
            if conditional:
                fall(depth)
        elif base in ("tbb", "tbh"):
            raise AnalysisError(f"{where}: table branch '{base} {ins.operands}' (indirect jump)")
        elif base in ("udf",):
            pass  # a trap: the path ends
        elif base in ("svc", "blxns", "bxns"):
            raise AnalysisError(f"{where}: '{base}' not analysed")
        else:
            delta, returns = stack_effect(base, ins.operands, where)
            after = depth + delta
            if after < 0:
                raise AnalysisError(f"{where}: pops {-delta} B with only {depth} B on the stack")
            frame = max(frame, after)
            if returns:
                if after != 0:
                    raise AnalysisError(f"{where}: returns with {after} B still on the stack")
            else:
                fall(after)
            if conditional:
                fall(depth)  # the instruction may not execute
        for successor, at_depth in follow:
            work.append((successor, at_depth, next_it))
    function.frame = frame
    function.calls = sorted(calls)


def worst_paths(root, functions):
    """Worst depth from root and its path [(name, bytes it adds)], over a DAG."""
    memo = {}
    active = []  # the call chain being walked, to name a cycle

    def walk(name):
        if name in memo:
            return memo[name]
        if name in active:
            cycle = active[active.index(name):] + [name]
            raise AnalysisError("recursion: " + " > ".join(cycle))
        if name not in functions:
            raise AnalysisError(f"{name}: called but not in the disassembly")
        function = functions[name]
        active.append(name)
        analyse(function, functions)
        best = (function.frame, [(name, function.frame)])
        for depth, callee, _ in function.calls:
            below, path = walk(callee)
            if depth + below > best[0]:
                best = (depth + below, [(name, depth)] + path)
        active.pop()
        memo[name] = best
        return best

    result = walk(root)
    return result, sorted(memo)


def read_stack_usage(paths):
    """{function: (bytes, qualifier)} from GCC -fstack-usage files."""
    usage = {}
    for path in paths:
        with open(path) as f:
            for line in f:
                fields = line.rstrip("\n").split("\t")
                if len(fields) != 3:
                    continue
                name = fields[0].rsplit(":", 1)[-1]
                usage[name] = (int(fields[1]), fields[2])
    return usage


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--objdump", default="arm-none-eabi-objdump")
    parser.add_argument("--elf", required=True)
    parser.add_argument("--root", default="reset_handler")
    parser.add_argument("--label", default=None, help="printed before the figures")
    parser.add_argument("--su", action="append", default=[], help="a GCC -fstack-usage file")
    args = parser.parse_args()
    label = args.label or args.elf
    try:
        text = subprocess.run([args.objdump, "-d", args.elf], check=True, capture_output=True,
                              text=True).stdout
        functions = parse_objdump(text)
        if args.root not in functions:
            raise AnalysisError(f"root {args.root} not in {args.elf}")
        (worst, path), reached = worst_paths(args.root, functions)
        # Every function reachable from the root has been analysed (walk() raises
        # otherwise); state it with the count.
        missing = [n for n in reached if functions[n].frame is None]
        if missing:
            raise AnalysisError("no frame for " + ", ".join(missing))
        shown = []
        for name, adds in path:
            frame = functions[name].frame
            shown.append(f"{name} {adds}" + ("" if adds == frame else f" (frame {frame})"))
        print(f"{label}: worst stack {worst} B: " + " > ".join(shown))
        print(f"  {len(reached)} functions reachable from {args.root}, every one analysed; frames (B): "
              + ", ".join(f"{n} {functions[n].frame}" for n in reached))
        if args.su:
            usage = read_stack_usage(args.su)
            compared = []
            for name in sorted(usage):
                if name not in functions:
                    continue  # not linked (--gc-sections dropped it)
                if functions[name].frame is None:
                    analyse(functions[name], functions)
                gcc, qualifier = usage[name]
                if qualifier != "static" or gcc != functions[name].frame:
                    raise AnalysisError(f"{name}: frame {functions[name].frame} B from the disassembly, "
                                        f"-fstack-usage says {gcc} B ({qualifier})")
                compared.append(f"{name} {gcc} B")
            if not compared:
                raise AnalysisError("none of the -fstack-usage functions is in the image")
            print("  agrees with -fstack-usage: " + ", ".join(compared))
    except AnalysisError as error:
        print(f"stack_depth.py: {label}: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
