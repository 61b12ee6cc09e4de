#!/usr/bin/env python3
"""Reads an MCAP file that `fuzzynav run --mcap` wrote, with the `mcap`
package from PyPI (the reader Foxglove's Python tools use).

Usage: mcap-check.py RUN.mcap
Checks that every message parses as JSON and has every field its channel's
JSON Schema requires (all the way down, with the types it names). Prints one
JSON document: per topic the schema name, schema and message encodings and
the message count; the file's metadata records. Exits non-zero, naming the
topic and message, on the first message that does not conform. Used by
crates/fuzzynav/tests/interop_mcap.rs.
"""
import json
import sys

from mcap.reader import make_reader

TYPES = {
    "object": dict,
    "array": list,
    "string": str,
    "boolean": bool,
}


def conforms(value, schema, at):
    """The first way `value` breaks `schema` (a subset of JSON Schema), or None."""
    kind = schema.get("type")
    if kind == "number":
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    elif kind == "integer":
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif kind in TYPES:
        ok = isinstance(value, TYPES[kind])
    else:
        ok = True
    if not ok:
        return f"{at}: not {kind}"
    if kind == "object":
        for field in schema.get("required", []):
            if field not in value:
                return f"{at}: no field {field}"
        for field, sub in schema.get("properties", {}).items():
            if field in value:
                why = conforms(value[field], sub, f"{at}.{field}")
                if why:
                    return why
    if kind == "array" and "items" in schema:
        for i, item in enumerate(value):
            why = conforms(item, schema["items"], f"{at}[{i}]")
            if why:
                return why
    return None


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: mcap-check.py RUN.mcap")
    path = sys.argv[1]
    topics = {}
    schemas = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        for channel in summary.channels.values():
            schema = summary.schemas[channel.schema_id]
            schemas[channel.topic] = json.loads(schema.data)
            topics[channel.topic] = {
                "schema": schema.name,
                "schema_encoding": schema.encoding,
                "message_encoding": channel.message_encoding,
                "count": 0,
            }
        for _schema, channel, message in reader.iter_messages():
            n = topics[channel.topic]["count"]
            value = json.loads(message.data)
            why = conforms(value, schemas[channel.topic], f"{channel.topic}[{n}]")
            if why:
                sys.exit(f"{path}: {why}")
            topics[channel.topic]["count"] = n + 1
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    json.dump({"topics": topics, "metadata": metadata}, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
