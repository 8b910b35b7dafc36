//! System descriptions: the `SystemStructure.ssd` of an SSP 1.0 package
//! (components with their FMU, connectors, inline parameter values,
//! connections, the default experiment), read and written.

use crate::fmu::Value;
use crate::MasterError;
use quick_xml::events::{BytesStart, Event};
use std::io::Write;
use std::path::{Path, PathBuf};

/// A component: an FMU under a name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Component {
    pub name: String,
    /// The FMU, relative to the SSP's root (`resources/X.fmu`).
    pub source: String,
    /// `(name, kind)` of its connectors (`input`, `output`, `parameter`).
    pub connectors: Vec<(String, String)>,
    /// Start values set before initialisation.
    pub parameters: Vec<(String, Value)>,
}

/// `start.connector → end.connector`.
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

/// A system.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SystemDescription {
    pub name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

/// The attribute `key` (by local name), unescaped.
fn attr(e: &BytesStart, key: &str) -> Option<String> {
    e.attributes().flatten().find_map(|a| {
        let k = a.key.local_name();
        if k.as_ref() != key.as_bytes() {
            return None;
        }
        Some(match a.unescape_value() {
            Ok(v) => v.into_owned(),
            Err(_) => String::from_utf8_lossy(&a.value).into_owned(),
        })
    })
}

impl SystemDescription {
    /// Parses `SystemStructure.ssd` text.
    pub fn parse(xml: &str) -> Result<SystemDescription, MasterError> {
        let mut r = quick_xml::Reader::from_str(xml);
        let mut sys = SystemDescription::default();
        let mut in_component = false;
        let mut parameter: Option<String> = None;
        loop {
            let ev = r
                .read_event()
                .map_err(|e| MasterError::new(format!("SystemStructure.ssd: {e}")))?;
            let (e, empty) = match &ev {
                Event::Start(e) => (e.clone(), false),
                Event::Empty(e) => (e.clone(), true),
                Event::End(e) => {
                    match e.local_name().as_ref() {
                        b"Component" => in_component = false,
                        b"Parameter" => parameter = None,
                        _ => {}
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            match e.local_name().as_ref() {
                b"System" if sys.name.is_empty() => sys.name = attr(&e, "name").unwrap_or_default(),
                b"Component" => {
                    let name = attr(&e, "name")
                        .ok_or_else(|| MasterError::new("a Component has no name"))?;
                    let source = attr(&e, "source").ok_or_else(|| {
                        MasterError::new(format!("component `{name}` has no source"))
                    })?;
                    sys.components.push(Component {
                        name,
                        source,
                        ..Component::default()
                    });
                    in_component = !empty;
                }
                b"Connector" if in_component => {
                    if let (Some(c), Some(n), Some(k)) = (
                        sys.components.last_mut(),
                        attr(&e, "name"),
                        attr(&e, "kind"),
                    ) {
                        c.connectors.push((n, k));
                    }
                }
                b"Parameter" if in_component => parameter = attr(&e, "name"),
                tag @ (b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration") => {
                    let (Some(p), Some(c), Some(v)) = (
                        parameter.as_ref(),
                        sys.components.last_mut(),
                        attr(&e, "value"),
                    ) else {
                        continue;
                    };
                    let bad = || {
                        MasterError::new(format!(
                            "parameter `{p}`: `{v}` is not a value of its type"
                        ))
                    };
                    let value = match tag {
                        b"Real" => Value::Real(v.parse().map_err(|_| bad())?),
                        b"Integer" | b"Enumeration" => {
                            Value::Integer(v.parse().map_err(|_| bad())?)
                        }
                        b"Boolean" => Value::Boolean(matches!(v.as_str(), "true" | "1")),
                        _ => Value::String(v.clone()),
                    };
                    c.parameters.push((p.clone(), value));
                }
                b"Connection" => {
                    let get = |k: &str| {
                        attr(&e, k)
                            .ok_or_else(|| MasterError::new(format!("a Connection has no {k}")))
                    };
                    sys.connections.push(Connection {
                        start_element: get("startElement")?,
                        start_connector: get("startConnector")?,
                        end_element: get("endElement")?,
                        end_connector: get("endConnector")?,
                    });
                }
                b"DefaultExperiment" => {
                    sys.start_time = attr(&e, "startTime")
                        .and_then(|s| s.parse().ok())
                        .unwrap_or(0.0);
                    sys.stop_time = attr(&e, "stopTime").and_then(|s| s.parse().ok());
                }
                _ => {}
            }
        }
        Ok(sys)
    }

    /// The SSD XML of the system (SSP 1.0, inline parameter values).
    pub fn to_xml(&self) -> String {
        let esc = |s: &str| {
            s.replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('>', "&gt;")
                .replace('"', "&quot;")
        };
        let mut x = String::from(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription version=\"1.0\" name=\"",
        );
        x += &esc(&self.name);
        x += "\" xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\">\n";
        x += &format!(
            "  <ssd:System name=\"{}\">\n    <ssd:Elements>\n",
            esc(&self.name)
        );
        for c in &self.components {
            x += &format!(
                "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"{}\">\n",
                esc(&c.name),
                esc(&c.source)
            );
            if !c.connectors.is_empty() {
                x += "        <ssd:Connectors>\n";
                for (n, k) in &c.connectors {
                    x += &format!(
                        "          <ssd:Connector name=\"{}\" kind=\"{}\"/>\n",
                        esc(n),
                        esc(k)
                    );
                }
                x += "        </ssd:Connectors>\n";
            }
            if !c.parameters.is_empty() {
                x += "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n";
                x += &format!("              <ssv:ParameterSet version=\"1.0\" name=\"{}\">\n                <ssv:Parameters>\n", esc(&c.name));
                for (n, v) in &c.parameters {
                    let body = match v {
                        Value::Real(r) => format!("<ssv:Real value=\"{r:?}\"/>"),
                        Value::Integer(i) => format!("<ssv:Integer value=\"{i}\"/>"),
                        Value::Boolean(b) => format!("<ssv:Boolean value=\"{b}\"/>"),
                        Value::String(s) => format!("<ssv:String value=\"{}\"/>", esc(s)),
                    };
                    x += &format!(
                        "                  <ssv:Parameter name=\"{}\">{body}</ssv:Parameter>\n",
                        esc(n)
                    );
                }
                x += "                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n";
            }
            x += "      </ssd:Component>\n";
        }
        x += "    </ssd:Elements>\n    <ssd:Connections>\n";
        for c in &self.connections {
            x += &format!(
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
                esc(&c.start_element),
                esc(&c.start_connector),
                esc(&c.end_element),
                esc(&c.end_connector)
            );
        }
        x += "    </ssd:Connections>\n  </ssd:System>\n";
        x += &format!(
            "  <ssd:DefaultExperiment startTime=\"{:?}\"",
            self.start_time
        );
        if let Some(t) = self.stop_time {
            x += &format!(" stopTime=\"{t:?}\"");
        }
        x += "/>\n</ssd:SystemStructureDescription>\n";
        x
    }
}

/// An SSP package unpacked: its system and the folder its sources are in.
pub struct Ssp {
    pub system: SystemDescription,
    pub root: PathBuf,
}

impl Ssp {
    /// Unpacks `path` into `dir` and reads its `SystemStructure.ssd`.
    pub fn open(path: &Path, dir: &Path) -> Result<Ssp, MasterError> {
        let xml = crate::unpack(path, dir, "SSP", "SystemStructure.ssd")?;
        Ok(Ssp {
            system: SystemDescription::parse(&xml)
                .map_err(|e| MasterError::new(format!("{}: {e}", path.display())))?,
            root: dir.to_owned(),
        })
    }
}

/// Writes an SSP: `system`'s SSD and each component's FMU from `fmus`
/// (`source` → file on disk).
pub fn write_ssp(
    path: &Path,
    system: &SystemDescription,
    fmus: &[(String, PathBuf)],
) -> Result<(), MasterError> {
    let err = |e: &dyn std::fmt::Display| MasterError::new(format!("{}: {e}", path.display()));
    let file = std::fs::File::create(path).map_err(|e| err(&e))?;
    let mut z = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    z.start_file("SystemStructure.ssd", opts)
        .map_err(|e| err(&e))?;
    z.write_all(system.to_xml().as_bytes())
        .map_err(|e| err(&e))?;
    for (source, file) in fmus {
        let bytes = std::fs::read(file).map_err(|e| err(&format!("{}: {e}", file.display())))?;
        z.start_file(source.as_str(), opts).map_err(|e| err(&e))?;
        z.write_all(&bytes).map_err(|e| err(&e))?;
    }
    z.finish().map_err(|e| err(&e))?;
    Ok(())
}
