"""The experiment files of issue 4's speed target, shared by compare_python_loop.py and
machine_state_probe.py: experiments/nakayama2015/bilinear-plant.yaml with the arm's path made
absolute and the SDRE controller alone, once with CVODE (the file's plant) and once with the exact
zero-order-hold step (`plant: {integrator: exact}`)."""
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
