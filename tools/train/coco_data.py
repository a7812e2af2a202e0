"""COCO-format detection data for training: strict validation, then images and boxes in memory.

A data set is a folder (or an annotations.json path) in COCO format: `images` (id, file_name,
width, height), `annotations` (image_id, category_id, bbox [x, y, w, h] in pixels) and
`categories` (id, name). Category names are mapped onto the model's classes with a class map;
every problem is collected and reported with the file and the entry at fault before any
training starts.
"""
import json
import os

import numpy as np

# Boxes may touch the border; a renderer's rounding can put an edge this far outside.
EDGE_TOLERANCE_PX = 0.5
MAX_REPORTED = 20


class DataError(Exception):
    """The data set cannot be used; `problems` lists each fault with its file and entry."""

    def __init__(self, path, problems):
        self.path = path
        self.problems = problems
        shown = problems[:MAX_REPORTED]
        more = len(problems) - len(shown)
        text = "%s: %d problem(s):\n  " % (path, len(problems)) + "\n  ".join(shown)
        if more > 0:
            text += "\n  ... and %d more" % more
        super().__init__(text)


def parse_class_map(classes, class_map):
    """Model classes (ordered names, ids 1..C) and SRC=DST renames of data set category names."""
    names = [c.strip() for c in classes.split(",") if c.strip()]
    if not names or len(set(names)) != len(names):
        raise ValueError("--classes must list distinct class names, e.g. bottle,tin_can")
    renames = {}
    for item in filter(None, (s.strip() for s in (class_map or "").split(","))):
        if "=" not in item:
            raise ValueError("--class-map entry '%s' is not SRC=DST" % item)
        src, dst = (s.strip() for s in item.split("=", 1))
        if dst not in names:
            raise ValueError("--class-map entry '%s': %s is not one of --classes %s" %
                             (item, dst, ",".join(names)))
        renames[src] = dst
    return names, renames


def _annotations_path(path):
    return os.path.join(path, "annotations.json") if os.path.isdir(path) else path


def _load_json(ann_path):
    try:
        with open(ann_path, "rb") as f:
            doc = json.load(f)
    except OSError as e:
        raise DataError(ann_path, ["cannot read: %s" % e.strerror])
    except ValueError as e:
        raise DataError(ann_path, ["not valid JSON: %s" % e])
    if not isinstance(doc, dict):
        raise DataError(ann_path, ["top level is not a JSON object"])
    for key in ("images", "annotations", "categories"):
        if not isinstance(doc.get(key), list):
            raise DataError(ann_path, ["'%s' is missing or not a list" % key])
    return doc


def _category_classes(doc, names, renames, problems):
    cat_to_class = {}
    for i, c in enumerate(doc["categories"]):
        if not isinstance(c, dict) or not isinstance(c.get("id"), int) or \
                not isinstance(c.get("name"), str):
            problems.append("categories[%d]: needs an integer id and a name" % i)
            continue
        name = renames.get(c["name"], c["name"])
        if name not in names:
            problems.append("categories[%d] (id %d, '%s'): unknown class; the model's classes are "
                            "%s (map it with --class-map %s=CLASS)" %
                            (i, c["id"], c["name"], ",".join(names), c["name"]))
            continue
        cat_to_class[c["id"]] = names.index(name) + 1
    return cat_to_class


def _check_images(doc, root, size, problems):
    images = {}
    for i, im in enumerate(doc["images"]):
        where = "images[%d]" % i
        if not isinstance(im, dict) or not isinstance(im.get("id"), int) or \
                not isinstance(im.get("file_name"), str):
            problems.append(where + ": needs an integer id and a file_name")
            continue
        where += " (%s)" % im["file_name"]
        if im["id"] in images:
            problems.append(where + ": duplicate image id %d" % im["id"])
            continue
        if (im.get("width"), im.get("height")) != (size[1], size[0]):
            problems.append(where + ": size %sx%s is not the model input %dx%d" %
                            (im.get("width"), im.get("height"), size[1], size[0]))
            continue
        path = os.path.join(root, im["file_name"])
        if not os.path.isfile(path):
            problems.append(where + ": image file %s is missing" % path)
            continue
        images[im["id"]] = path
    return images


def _check_box(a, images, cat_to_class, size, where):
    if a.get("image_id") not in images:
        return "%s: image_id %s is not in images" % (where, a.get("image_id"))
    if a.get("category_id") not in cat_to_class:
        return "%s: category_id %s is unknown or unmapped" % (where, a.get("category_id"))
    b = a.get("bbox")
    if not (isinstance(b, list) and len(b) == 4 and all(isinstance(v, (int, float)) for v in b)):
        return "%s: bbox must be [x, y, w, h] numbers" % where
    x, y, w, h = (float(v) for v in b)
    if not all(np.isfinite([x, y, w, h])) or w <= 0 or h <= 0:
        return "%s: bbox %s has no area" % (where, b)
    t = EDGE_TOLERANCE_PX
    if x < -t or y < -t or x + w > size[1] + t or y + h > size[0] + t:
        return "%s: bbox %s lies outside the %dx%d image" % (where, b, size[1], size[0])
    return None


def _collect_boxes(doc, images, cat_to_class, size, problems):
    boxes = {k: [] for k in images}
    for i, a in enumerate(doc["annotations"]):
        if not isinstance(a, dict):
            problems.append("annotations[%d]: not an object" % i)
            continue
        where = "annotations[%d] (id %s, image %s)" % (i, a.get("id"), a.get("image_id"))
        err = _check_box(a, images, cat_to_class, size, where)
        if err:
            problems.append(err)
            continue
        x, y, w, h = (float(v) for v in a["bbox"])
        # Normalised [ymin, xmin, ymax, xmax] clipped to the image, and the model class
        # (negated for a crowd box: an ignore region in training, ssd_targets.encode).
        cls = cat_to_class[a["category_id"]]
        boxes[a["image_id"]].append((max(y, 0) / size[0], max(x, 0) / size[1],
                                     min(y + h, size[0]) / size[0], min(x + w, size[1]) / size[1],
                                     -cls if a.get("iscrowd", 0) else cls))
    return boxes


def _read_pgm(data):
    # Binary PGM (P5), 8 bit: magic, width, height, maxval, one whitespace, then the pixels.
    fields, pos = [], 2
    while len(fields) < 3:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while end < len(data) and not data[end:end + 1].isspace():
            end += 1
        fields.append(int(data[pos:end]))
        pos = end
    w, h, maxval = fields
    if maxval != 255:
        raise ValueError("PGM maxval %d is not 255" % maxval)
    pix = np.frombuffer(data, np.uint8, w * h, pos + 1)
    return pix.reshape(h, w)


def read_gray(path):
    """An 8-bit grayscale frame from a PGM (P5), PNG, JPEG, BMP or GIF file."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:2] == b"P5":
        return _read_pgm(data)
    import tensorflow as tf
    img = tf.io.decode_image(data, channels=1, expand_animations=False).numpy()
    return img[:, :, 0]


class CocoSet:
    """A validated data set: ids, image paths and boxes per image ([n, 5] float32: normalised
    ymin, xmin, ymax, xmax and the model class 1..C, negated for crowd boxes)."""

    def __init__(self, path, names, renames, size=(240, 320)):
        ann_path = _annotations_path(path)
        doc = _load_json(ann_path)
        root = os.path.dirname(ann_path)
        problems = []
        cat_to_class = _category_classes(doc, names, renames, problems)
        images = _check_images(doc, root, size, problems)
        boxes = _collect_boxes(doc, images, cat_to_class, size, problems)
        if not images and not problems:
            problems.append("no images")
        if problems:
            raise DataError(ann_path, problems)
        self.path = ann_path
        self.doc = doc
        self.size = size
        self.names = names
        self.cat_to_class = cat_to_class
        self.ids = sorted(images)
        self.files = [images[i] for i in self.ids]
        self.boxes = [np.asarray(boxes[i], np.float32).reshape(-1, 5) for i in self.ids]

    def __len__(self):
        return len(self.ids)

    def load_images(self, progress=None):
        """All frames as one uint8 array [N, H, W] (grayscale; colour files are converted)."""
        out = np.empty((len(self.files),) + tuple(self.size), np.uint8)
        for k, f in enumerate(self.files):
            try:
                a = read_gray(f)
            except (OSError, ValueError) as e:
                raise DataError(self.path, ["%s: cannot decode image: %s" % (f, e)])
            if a.shape != tuple(self.size):
                raise DataError(self.path, ["%s: decoded size %s is not %s" % (f, a.shape, self.size)])
            out[k] = a
            if progress and (k + 1) % 2000 == 0:
                progress(k + 1, len(self.files))
        return out

    def stats(self):
        n = np.asarray([int((b[:, 4] > 0).sum()) for b in self.boxes])
        crowd = sum(int((b[:, 4] < 0).sum()) for b in self.boxes)
        return {"images": len(self), "boxes": int(n.sum()), "crowd": crowd,
                "images_without_boxes": int((n == 0).sum())}
