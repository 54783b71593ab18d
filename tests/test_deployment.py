"""docker-compose.yml and the Dockerfile, checked against the code (no Docker engine here)."""

from __future__ import annotations

import re
from pathlib import Path

import yaml
from orbitwright.api import app

REPO = Path(__file__).resolve().parents[1]


def _compose() -> dict[str, object]:
    doc = yaml.safe_load((REPO / "docker-compose.yml").read_text())
    assert isinstance(doc, dict)
    return doc


def test_every_service_builds_from_an_existing_context_and_dockerfile() -> None:
    services = _compose()["services"]
    assert isinstance(services, dict) and services
    for name, svc in services.items():
        build = svc.get("build")
        if build is None:
            continue
        ctx = REPO / build["context"]
        assert ctx.is_dir(), name
        dockerfile = ctx / build.get("dockerfile", "Dockerfile")
        assert dockerfile.is_file(), name
        for src in re.findall(r"^COPY\s+(\S+)\s", dockerfile.read_text(), flags=re.M):
            assert (ctx / src).exists(), f"{name}: COPY {src} does not exist"


def test_app_command_names_the_real_asgi_app_and_its_port_is_published() -> None:
    svc = _compose()["services"]["app"]  # type: ignore[index]
    cmd = svc["command"]
    assert cmd[:2] == ["uvicorn", "orbitwright.api:app"]
    module, attr = cmd[1].split(":")
    assert module == "orbitwright.api" and attr == "app" and app is not None
    port = cmd[cmd.index("--port") + 1]
    published = [p.split(":")[-1] for p in svc["ports"]]
    assert port in published
    dockerfile = (REPO / "Dockerfile").read_text()
    assert f"EXPOSE {port}" in dockerfile


def test_environment_variables_are_read_by_the_code() -> None:
    src = "\n".join(p.read_text() for p in (REPO / "backend" / "src").rglob("*.py"))
    for svc in _compose()["services"].values():  # type: ignore[union-attr]
        for var in (svc.get("environment") or {}):
            assert var in src, f"{var} is set in docker-compose.yml but no code reads it"
    for var in re.findall(r"^ENV\s+(.*)$", (REPO / "Dockerfile").read_text(), flags=re.M):
        for name in re.findall(r"([A-Z_]+)=", var):
            if name.startswith("ORBITWRIGHT_"):
                assert name in src, name
