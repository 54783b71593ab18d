# Orbitwright service image: the Python runtime with the backend and the repo's shared/
# (plan schema, presets). Build: docker build -t orbitwright .
FROM python:3.11-slim AS runtime
ENV PYTHONDONTWRITEBYTECODE=1 PYTHONUNBUFFERED=1 \
    ORBITWRIGHT_PRESETS_DIR=/app/shared/presets
WORKDIR /app
COPY backend/ backend/
COPY shared/ shared/
COPY README.md README.md
RUN pip install --no-cache-dir -e backend
EXPOSE 8000
CMD ["uvicorn", "orbitwright.api:app", "--host", "0.0.0.0", "--port", "8000"]
