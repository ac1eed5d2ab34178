"""What the scripts of issue 4's speed target share. The experiment files, for
compare_python_loop.py, machine_state_probe.py and process_timeline.py:
experiments/nakayama2015/bilinear-plant.yaml with the arm's path made absolute and the SDRE
controller alone, once with CVODE (the file's plant) and once with the exact zero-order-hold step
(`plant: {integrator: exact}`). And the command line of the last two: BUILD_DIR and --repeats N."""
import argparse
import pathlib

root = pathlib.Path(__file__).resolve().parent.parent


def write_experiments(folder):
    """Writes FOLDER/sdre.yaml (CVODE) and FOLDER/exact.yaml (the exact hold); returns their paths."""
    folder = pathlib.Path(folder)
    text = (root / "experiments/nakayama2015/bilinear-plant.yaml").read_text()
    text = text.replace("arm: ../../", f"arm: {root}/")
    text = "\n".join(line for line in text.splitlines() if "name: LQR" not in line) + "\n"
    cvode, exact = folder / "sdre.yaml", folder / "exact.yaml"
    cvode.write_text(text)
    exact.write_text(text.replace("plant: {model: bilinear,",
                                  "plant: {model: bilinear, integrator: exact,"))
    return cvode, exact


def argument_parser(default_repeats):
    """A parser with the scripts' common arguments: BUILD_DIR (default build) and --repeats N."""
    p = argparse.ArgumentParser()
    p.add_argument("build", nargs="?", default="build")
    p.add_argument("--repeats", type=int, default=default_repeats)
    return p


def parse_with_sdre(p):
    """P's arguments and the build's bin/sdre; an argparse error if --repeats < 1 or if sdre is
    not built."""
    a = p.parse_args()
    if a.repeats < 1:
        p.error("--repeats: expected 1 or more")
    sdre = pathlib.Path(a.build).resolve() / "bin" / "sdre"
    if not sdre.exists():
        p.error(f"{sdre}: not built (make build)")
    return a, sdre
