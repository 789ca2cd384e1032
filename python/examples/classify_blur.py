"""Render a benchmark, make two test images from it with numpy -- one with
noise added, one blurred -- classify each difference with vkvr, and plot the
classification with matplotlib.

    python classify_blur.py [--spec SPEC] [--size N] [--out FOLDER]

Noise is what an edge-preserving filter removes, so the noisy image's
difference is mostly noise; a blur moves the volume's edges and gradients
coherently, so the blurred image's difference is mostly structured.
Writes FOLDER/classification.png and prints one line per test image.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt
import numpy as np

import vkvr


def blurred(image: np.ndarray) -> np.ndarray:
    """A 3 x 3 box blur of the colour channels (edges replicated)."""
    padded = np.pad(image[..., :3], ((1, 1), (1, 1), (0, 0)), mode="edge")
    h, w = image.shape[:2]
    out = sum(padded[dy:dy + h, dx:dx + w] for dy in range(3) for dx in range(3)) / 9
    return np.dstack([out, image[..., 3:]]).astype(np.float32)


def noisy(image: np.ndarray, sigma: float, seed: int = 1) -> np.ndarray:
    """Gaussian noise of standard deviation sigma on the colour channels of the volume's pixels."""
    rng = np.random.default_rng(seed)
    out = image.copy()
    volume = np.any(image[..., :3] > 0, axis=2)
    out[volume, :3] += rng.normal(0, sigma, size=(int(volume.sum()), 3)).astype(np.float32)
    return out


def main() -> None:
    here = pathlib.Path(__file__).resolve().parent
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--spec", default=str(here.parent.parent / "specs" / "spx.json"))
    parser.add_argument("--size", type=int, default=128)
    parser.add_argument("--out", default="classify_blur")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    benchmark = vkvr.render(args.spec, method="exact", width=args.size, height=args.size)
    tests = {"noise": noisy(benchmark, 0.02), "blur": blurred(benchmark)}
    fig, axes = plt.subplots(len(tests), 5, figsize=(15, 3.4 * len(tests)))
    for row, (name, image) in zip(axes, tests.items()):
        c = vkvr.compare(image, benchmark, spec=args.spec)
        combined = c.channels.combined
        shares = combined.shares
        print(f"{name}: dominant {combined.dominant} (noise {shares.noise:.2f}, bias {shares.bias:.2f}, "
              f"structured {shares.structured:.2f}); M_noise {combined.noise.M_noise:.4g}, "
              f"M_bias {combined.bias.M_bias:.4g}, M_struc {combined.structured.M_struc:.4g}")
        k = vkvr.CHANNELS.index("combined")
        row[0].imshow(np.clip(image[..., :3], 0, 1))
        row[0].set_title(f"{name}: A")
        for ax, label in zip(row[1:4], ("D", "X", "SD")):
            ax.imshow(getattr(c, label)[..., k], cmap="RdBu_r", vmin=-0.1, vmax=0.1)
            ax.set_title(f"{label} (combined)")
        row[4].bar(["noise", "bias", "structured"], [shares.noise, shares.bias, shares.structured],
                   color=["#888", "#c84", "#48c"])
        row[4].set_ylim(0, 1)
        row[4].set_title(f"shares: {combined.dominant}")
        for ax in row[:4]:
            ax.set_axis_off()
    fig.tight_layout()
    fig.savefig(out / "classification.png", dpi=80)
    print(f"wrote {out / 'classification.png'}")


if __name__ == "__main__":
    main()
