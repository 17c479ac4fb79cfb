"""scipy's ARPACK (shift-invert Lanczos, eigsh with sigma) on the K and M that vbi assembles
(issue 27). Writes the frequencies in Hz, one a line, and prints the solve's time.

  cargo run --release --example dump_matrices -- benches/peers/modes_20k.toml DIR
  python3 benches/peers/arpack_modes.py DIR 300 > arpack_hz.txt
"""
import sys
import time

import numpy as np
import scipy.io
import scipy.sparse.linalg as sla


def main():
    folder, count = sys.argv[1], int(sys.argv[2])
    k = scipy.io.mmread(f"{folder}/K.mtx").tocsc()
    m = scipy.io.mmread(f"{folder}/M.mtx").tocsc()
    t0 = time.perf_counter()
    # sigma = 0: K is positive definite (pinned span); which='LM' of (K - sigma M)^-1 M
    w = sla.eigsh(k, count, m, sigma=0.0, which="LM", return_eigenvectors=False)
    t = time.perf_counter() - t0
    hz = np.sqrt(np.sort(w)) / (2.0 * np.pi)
    for f in hz:
        print(f"{f:.17e}")
    print(f"eigsh: {count} modes of {k.shape[0]} DOFs in {t:.2f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
