# Orbitwright: the API service. (PostgreSQL storage and the dashboard arrive with their
# own issues.) No Docker engine runs on the development machines: tests/test_deployment.py
# checks this file against the code.
services:
  app:
    build:
      context: .
      dockerfile: Dockerfile
    command: ["uvicorn", "orbitwright.api:app", "--host", "0.0.0.0", "--port", "8000"]
    ports:
      - "127.0.0.1:8000:8000"
    environment:
      ORBITWRIGHT_PRESETS_DIR: /app/shared/presets
    healthcheck:
      test: ["CMD", "python", "-c",
             "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/health')"]
      interval: 10s
      timeout: 3s
      retries: 5
