import os

from hypothesis import settings

os.environ.setdefault("MPLBACKEND", "Agg")

# No per-example deadline: on a loaded 2-core CI machine a slow example is not a failure.
# A failing example is printed with its reproduction blob.
settings.register_profile("course", deadline=None, print_blob=True)
settings.load_profile("course")
