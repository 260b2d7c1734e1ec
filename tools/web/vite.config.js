import { defineConfig } from 'vite';

// base './' so that `sinew serve` can serve dist/ at / (or under any prefix) without rewriting URLs.
// The dev server proxies /api to a running `sinew serve` (SINEW_API, default port 8080).
export default defineConfig({
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, chunkSizeWarningLimit: 1500 },
  server: {
    proxy: { '/api': process.env.SINEW_API || 'http://127.0.0.1:8080' },
  },
});
