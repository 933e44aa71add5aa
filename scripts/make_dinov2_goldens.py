#!/usr/bin/env python3
"""Golden tensors for perception/src/model/dinov2.rs from HF transformers' `Dinov2Model`.

    "$VENV/bin/pip" install torch transformers safetensors   # VENV: any virtual environment
    "$VENV/bin/python" scripts/make_dinov2_goldens.py --out perception/tests/data/dinov2_golden.safetensors

No pretrained weights are downloaded: a tiny `Dinov2Config` (hidden 16, 2 layers, 2 heads,
patch 14, image_size 28: a 2 × 2 grid of position embeddings) is initialised from a fixed seed,
and then every parameter is redrawn from a seeded generator (weight matrices with std
1/sqrt(fan_in), vectors with std 0.3, LayerNorm weights around 1, layer scales around 0.5; HF's own init sets the
layer-scale factors to 1, the LayerNorms to 1/0 and the biases to 0, which would leave those
paths untested). The file holds

- `weights/<name>`: the weights, in the naming of the Hub's checkpoints
  (`encoder.layer.{i}.attention.attention.query.weight`, `…attention.output.dense…`; the
  Hub's files predate transformers 5, which renames them to `q_proj`/`o_proj` on loading);
- `input/image_u8` (2, 50, 70, 3): two seeded RGB images (H × W × 3, u8);
- `input/pixel_values` (2, 3, 42, 56): the images preprocessed as dinov2.rs documents
  (bilinear resize to 42 × 56, `torch.nn.functional.interpolate`, align_corners=False,
  no antialias; then /255 and ImageNet mean/std);
- `trace/position_embeddings` (1, 13, 16): the position embeddings interpolated (bicubic,
  HF's `interpolate_pos_encoding`) from the 2 × 2 grid to the input's 3 × 4;
- `trace/embeddings` (2, 13, 16): the embeddings' output (cls + patches + positions);
- `trace/hidden.{i}` (2, 13, 16): the output of encoder layer i (before the final LayerNorm);
- `trace/last_hidden_state` (2, 13, 16), `trace/pooler_output` (2, 16): the final LayerNorm's
  output and its cls token;
- `native/pixel_values` (1, 3, 28, 28), `native/last_hidden_state` (1, 5, 16): an input at
  the config's own size, where no interpolation happens.

The Rust test perception/tests/dinov2_golden.rs checks every tensor within 1e-5; CI needs
no Python.
"""

import argparse

import torch
import torch.nn.functional as F
from safetensors.torch import save_file
from transformers import Dinov2Config, Dinov2Model

IMAGENET_MEAN = (0.485, 0.456, 0.406)
IMAGENET_STD = (0.229, 0.224, 0.225)

# transformers 5 module names → the Hub checkpoints' names.
HUB_NAMES = [
    ("attention.q_proj", "attention.attention.query"),
    ("attention.k_proj", "attention.attention.key"),
    ("attention.v_proj", "attention.attention.value"),
    ("attention.o_proj", "attention.output.dense"),
]


def hub_name(name):
    for new, old in HUB_NAMES:
        name = name.replace(new, old)
    return name


def preprocess(image_u8, height, width):
    """(B, H, W, 3) u8 → (B, 3, height, width) f32: bilinear resize, /255, ImageNet mean/std."""
    x = image_u8.permute(0, 3, 1, 2).to(torch.float32)
    x = F.interpolate(x, size=(height, width), mode="bilinear", align_corners=False, antialias=False)
    x = x / 255.0
    mean = torch.tensor(IMAGENET_MEAN).view(1, 3, 1, 1)
    std = torch.tensor(IMAGENET_STD).view(1, 3, 1, 1)
    return (x - mean) / std


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="perception/tests/data/dinov2_golden.safetensors")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    torch.manual_seed(args.seed)
    config = Dinov2Config(
        hidden_size=16,
        num_hidden_layers=2,
        num_attention_heads=2,
        mlp_ratio=4,
        patch_size=14,
        image_size=28,
        num_channels=3,
        layer_norm_eps=1e-6,
        hidden_act="gelu",
        qkv_bias=True,
        layerscale_value=1.0,
        use_swiglu_ffn=False,
        attn_implementation="eager",
    )
    model = Dinov2Model(config).eval()
    generator = torch.Generator().manual_seed(args.seed + 1)
    with torch.no_grad():
        for name, p in model.named_parameters():
            noise = torch.randn(p.shape, generator=generator)
            if name.endswith("norm1.weight") or name.endswith("norm2.weight") or name == "layernorm.weight":
                p.copy_(1.0 + 0.2 * noise)
            elif "lambda1" in name:
                p.copy_(0.5 + 0.25 * noise)
            elif name.endswith(".weight") and p.dim() >= 2:
                # Weight matrices: std 1/sqrt(fan_in), so every intermediate stays O(1) and
                # an absolute tolerance of 1e-5 is a few f32 ulps of it.
                p.copy_(noise / p[0].numel() ** 0.5)
            else:
                p.copy_(0.3 * noise)

    image_u8 = torch.randint(0, 256, (2, 50, 70, 3), generator=generator, dtype=torch.uint8)
    pixel_values = preprocess(image_u8, 42, 56)
    native = torch.randn((1, 3, 28, 28), generator=generator)

    with torch.no_grad():
        embeddings = model.embeddings(pixel_values)
        pos = model.embeddings.interpolate_pos_encoding(embeddings, 42, 56)
        out = model(pixel_values, output_hidden_states=True)
        native_out = model(native)

    hidden = out.hidden_states  # embeddings, then every layer's output
    assert len(hidden) == config.num_hidden_layers + 1
    assert torch.equal(hidden[0], embeddings)

    tensors = {f"weights/{hub_name(k)}": v.contiguous() for k, v in model.state_dict().items()}
    tensors["input/image_u8"] = image_u8.contiguous()
    tensors["input/pixel_values"] = pixel_values.contiguous()
    tensors["trace/position_embeddings"] = pos.contiguous()
    tensors["trace/embeddings"] = embeddings.contiguous()
    for i, h in enumerate(hidden[1:]):
        tensors[f"trace/hidden.{i}"] = h.contiguous()
    tensors["trace/last_hidden_state"] = out.last_hidden_state.contiguous()
    tensors["trace/pooler_output"] = out.pooler_output.contiguous()
    tensors["native/pixel_values"] = native.contiguous()
    tensors["native/last_hidden_state"] = native_out.last_hidden_state.contiguous()
    import transformers

    save_file(
        tensors,
        args.out,
        metadata={
            "made_by": "scripts/make_dinov2_goldens.py",
            "seed": str(args.seed),
            "transformers": transformers.__version__,
            "torch": torch.__version__,
        },
    )
    total = sum(t.numel() * t.element_size() for t in tensors.values())
    print(f"wrote {args.out}: {len(tensors)} tensors, {total} bytes of data")


if __name__ == "__main__":
    main()
