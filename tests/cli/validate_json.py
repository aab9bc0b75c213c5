"""Validates a JSON file against one of the project's schemas (docs/*.schema.json).

usage: validate_json.py SCHEMA DOCUMENT
"""
import json
import pathlib
import sys
import warnings

import jsonschema

schema_path, document_path = map(pathlib.Path, sys.argv[1:3])
schemas = {}
for path in schema_path.parent.glob("*.schema.json"):
    schema = json.loads(path.read_text())
    schemas[schema["$id"]] = schema
schema = json.loads(schema_path.read_text())
document = json.loads(document_path.read_text())
try:  # jsonschema >= 4.18 resolves references through the referencing package
    from referencing import Registry, Resource

    registry = Registry().with_resources((uri, Resource.from_contents(s)) for uri, s in schemas.items())
    validator = jsonschema.Draft202012Validator(schema, registry=registry)
except ImportError:  # Debian 12's jsonschema 4.10
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        resolver = jsonschema.RefResolver.from_schema(schema, store=schemas)
    validator = jsonschema.Draft202012Validator(schema, resolver=resolver)
errors = sorted(validator.iter_errors(document), key=lambda e: list(e.path))
for error in errors[:10]:
    print(f"{document_path}: {'/'.join(map(str, error.path))}: {error.message}", file=sys.stderr)
if errors:
    sys.exit(1)
print(f"{document_path.name} is valid against {schema_path.name}")
