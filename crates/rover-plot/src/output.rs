//! File formats, PNG encoding and atomic writing.

use std::io::Write as _;
use std::path::Path;

use crate::error::PlotError;

/// The file formats a figure can be saved in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Format {
    /// 8-bit RGB PNG, at the figure's size in pixels.
    Png,
    /// SVG 1.1 at the figure's size in pixels; text is drawn as glyph
    /// outlines, so it needs no font where it is viewed.
    Svg,
}

impl Format {
    /// The format named by `path`'s extension (`png` or `svg`, any case).
    ///
    /// # Errors
    /// [`PlotError::UnsupportedFormat`] for any other or no extension.
    pub fn from_path(path: &Path) -> Result<Self, PlotError> {
        let extension = path.extension().map(|e| e.to_string_lossy().into_owned());
        match extension.as_deref().map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(Self::Png),
            Some("svg") => Ok(Self::Svg),
            _ => Err(PlotError::UnsupportedFormat { path: path.to_owned(), extension }),
        }
    }

    /// The usual file extension, without the dot.
    #[must_use]
    pub fn extension(self) -> &'static str {
        match self {
            Self::Png => "png",
            Self::Svg => "svg",
        }
    }
}

/// Encodes an RGB8 buffer as PNG. Nothing in it depends on the time or the
/// machine, so the same pixels give the same bytes.
pub(crate) fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Balanced);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(out)
}

/// Writes `bytes` to `path` atomically: into a new temporary file in the same directory
/// (`.NAME.XXXXXX.tmp`, by `tempfile`), flushed to disk, then renamed over `path`. A reader
/// sees the old file or the new one, never half of one; on error the temporary file is
/// removed and `path` is untouched.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PlotError + '_ {
        move |source| PlotError::Io { path: path.to_owned(), source }
    }

    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| {
        io(path)(std::io::Error::new(std::io::ErrorKind::InvalidInput, "the path does not name a file"))
    })?;
    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(name);
    prefix.push(".");
    let mut builder = tempfile::Builder::new();
    // A figure is readable as any file the user creates (0666 less the umask, as
    // `File::create`), not only by its owner, tempfile's default for secrets.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut file = builder.prefix(&prefix).suffix(".tmp").tempfile_in(dir).map_err(io(dir))?;
    file.write_all(bytes).and_then(|()| file.as_file().sync_all()).map_err(io(path))?;
    file.persist(path).map(|_| ()).map_err(|e| io(path)(e.error))
}
