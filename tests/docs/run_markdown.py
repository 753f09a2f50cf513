#!/usr/bin/env python3
"""Runs every ```sh and ```python block of a Markdown file, in order, from the repository's root, and fails on the
first that fails (printing it and its output). So the commands a page shows cannot rot.

    run_markdown.py PAGE.md REPO_ROOT [--skip COMMAND]... [--python-path DIR]

A block is run whole: sh blocks with bash -euo pipefail, python blocks with this interpreter and PYTHONPATH=DIR
(relative to REPO_ROOT; the page says which). --skip leaves out a block whose text is exactly COMMAND (`make
test`, which is the test suite itself).
"""
import argparse
import os
import re
import subprocess
import sys
import time

BLOCK = re.compile(r"^```(sh|python)\n(.*?)^```\n", re.S | re.M)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("page")
    parser.add_argument("root")
    parser.add_argument("--skip", action="append", default=[])
    parser.add_argument("--python-path", default="")
    args = parser.parse_args()
    text = open(args.page, encoding="utf-8").read()
    blocks = BLOCK.findall(text)
    if not blocks:
        sys.exit(f"{args.page}: no sh or python blocks")
    env = dict(os.environ)
    # The `python3` the page's commands call is this interpreter (the one the module was built for).
    env["PATH"] = os.path.dirname(sys.executable) + os.pathsep + env.get("PATH", "")
    for number, (kind, body) in enumerate(blocks, 1):
        if body.strip() in args.skip:
            print(f"[{number}/{len(blocks)}] skipped: {body.strip()}")
            continue
        command = ["bash", "-euo", "pipefail", "-c", body] if kind == "sh" else [sys.executable, "-c", body]
        block_env = dict(env)
        if kind == "python" and args.python_path:
            block_env["PYTHONPATH"] = os.path.join(args.root, args.python_path)
        started = time.monotonic()
        done = subprocess.run(command, cwd=args.root, env=block_env, capture_output=True, text=True)
        seconds = time.monotonic() - started
        print(f"[{number}/{len(blocks)}] {kind}, {seconds:.1f} s, status {done.returncode}: {body.strip()[:100]}")
        if done.returncode != 0:
            print(f"--- block {number} of {args.page} failed:\n{body}--- stdout:\n{done.stdout}--- stderr:\n{done.stderr}")
            sys.exit(1)
    print(f"{args.page}: {len(blocks)} blocks ran")


if __name__ == "__main__":
    main()
