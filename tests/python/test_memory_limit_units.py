"""A memory-limit error gives its sizes in units that show them: a 1 MiB limit reads "1.00 MiB",
not "0.00 GiB" (fleet.contour's memory_limit, the core's check_memory)."""
import re
import sys

import numpy as np

import fleet

if not hasattr(fleet, "contour"):
    print("the numpy module is not built: skipped")
    sys.exit(77)
z, y, x = np.mgrid[-1:1:96j, -1:1:96j, -1:1:96j]
volume = np.sqrt(x * x + y * y + z * z).astype(np.float32)
try:
    fleet.contour(volume, [0.3, 0.5, 0.7], memory_limit=1 << 20)
except MemoryError as e:
    message = str(e)
else:
    print("FAIL: no MemoryError under a 1 MiB limit")
    sys.exit(1)
print(message)
ok = "memory limit of 1.00 MiB" in message and re.search(r"would need \d+\.\d\d (KiB|MiB)", message)
print("-", "ok" if ok else "FAIL: sizes not in readable units")
sys.exit(0 if ok else 1)
